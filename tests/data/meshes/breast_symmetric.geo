// The pre-operative breast of the symmetric case (paper §6.2) as a Gmsh mesh with the
// region names of <BreastGeometry> (docs/model.md): sphere R = 0.09 m centred at
// (0, -0.02, 0), kept y >= 0, minus the frontal wedge -alphaL < phi < alphaR around the
// y axis (phi from -z, positive towards -x). Lengths in metres.
//   gmsh -3 -format msh41 breast_symmetric.geo -o breast_symmetric.msh
SetFactory("OpenCASCADE");
R = 0.09; d = 0.02; aL = 30 * Pi / 180; aR = 30 * Pi / 180; h = R - d; a = Sqrt(R^2 - d^2);
tol = 1e-6;

Sphere(1) = {0, -d, 0, R};
Box(2) = {-1, 0, -1, 2, 1, 2};
BooleanIntersection(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
// The wedge: a prism over the triangle (axis, far point at phi = -alphaL, far point at +alphaR).
L = 0.5;
Point(101) = {0, -0.1, 0};
Point(102) = {L * Sin(aL), -0.1, -L * Cos(aL)};     // phi = -alphaL: (-sin(-aL), ., -cos(-aL))
Point(103) = {-L * Sin(aR), -0.1, -L * Cos(aR)};    // phi = +alphaR
Line(101) = {101, 102}; Line(102) = {102, 103}; Line(103) = {103, 101};
Curve Loop(101) = {101, 102, 103};
Plane Surface(101) = {101};
wedge[] = Extrude {0, 0.3, 0} { Surface{101}; };
BooleanDifference(20) = { Volume{3}; Delete; }{ Volume{wedge[1]}; Delete; };

// The base released next to each cut face over beta (docs/model.md): half-planes through the
// y axis at phi = alphaR + beta and phi = -(alphaL + beta) split the body, so that the base
// sectors between them and the cut faces are regions of their own (rearRight, rearLeft).
beta = 30 * Pi / 180;
pR = aR + beta; pL = -(aL + beta);
Point(201) = {0, -0.1, 0}; Point(202) = {0, 0.3, 0};
Point(203) = {-L * Sin(pR), 0.3, -L * Cos(pR)}; Point(204) = {-L * Sin(pR), -0.1, -L * Cos(pR)};
Point(205) = {-L * Sin(pL), 0.3, -L * Cos(pL)}; Point(206) = {-L * Sin(pL), -0.1, -L * Cos(pL)};
Line(201) = {201, 202}; Line(202) = {202, 203}; Line(203) = {203, 204}; Line(204) = {204, 201};
Line(205) = {202, 205}; Line(206) = {205, 206}; Line(207) = {206, 201};
Curve Loop(201) = {201, 202, 203, 204}; Plane Surface(201) = {201};
Curve Loop(202) = {201, 205, 206, 207}; Plane Surface(202) = {202};
BooleanFragments{ Volume{20}; Delete; }{ Surface{201, 202}; Delete; }
body[] = Volume{:};
// The parts of the two half-planes outside the body (they reach below y = 0) are not mesh.
loose[] = Surface{:};
For i In {0 : #loose[] - 1}
  bb[] = BoundingBox Surface{loose[i]};
  If (bb[1] < -tol)
    Recursive Delete { Surface{loose[i]}; }
  EndIf
EndFor

// Regions, surface by surface from their bounding boxes (xmin ymin zmin xmax ymax zmax).
// A planar face through the y axis at angle phi spans x in [0, -a sin phi] (or [-a sin phi, 0])
// and z in [-a cos phi, 0]: |xmax| or |xmin| tells the four such faces apart.
back[] = {}; rearLeft[] = {}; rearRight[] = {}; cutLeft[] = {}; cutRight[] = {}; skin[] = {};
// CombinedBoundary: the faces between the fragment volumes (the half-planes above) are not
// boundary; Boundary{} of several volumes would return them too, and they would become skin.
boundary[] = Abs(CombinedBoundary{ Volume{body[]}; });
For i In {0 : #boundary[] - 1}
  s = boundary[i];
  bb[] = BoundingBox Surface{s};
  If (bb[4] < tol)                      // on the trunk plane y = 0
    If (bb[3] > 0.5 * a * Sin(aL + beta) + tol && bb[0] > -tol)
      rearLeft[] += s;                  // x >= 0 up to a sin(60 deg), z <= 0: phi in [-alphaL - beta, -alphaL]
    ElseIf (bb[0] < -0.5 * a * Sin(aR + beta) - tol && bb[3] < tol)
      rearRight[] += s;
    Else
      back[] += s;
    EndIf
  ElseIf (bb[5] < tol && bb[0] > -tol && bb[3] < a * Sin(aL) + tol && bb[1] < tol)
    cutLeft[] += s;                     // the plane phi = -alphaL: x in [0, a sin alphaL]
  ElseIf (bb[5] < tol && bb[3] < tol && bb[0] > -a * Sin(aR) - tol && bb[1] < tol)
    cutRight[] += s;
  Else
    skin[] += s;
  EndIf
EndFor
axis[] = Curve In BoundingBox{-tol, -tol, -tol, tol, 1, tol};
sutureLeft[] = {};
sutureRight[] = {};
fold[] = {};
curves[] = Abs(CombinedBoundary{ Surface{skin[]}; });
For i In {0 : #curves[] - 1}
  c = curves[i];
  bb[] = BoundingBox Curve{c};
  If (bb[4] < tol && !(bb[0] < tol && bb[3] > -tol && bb[5] < tol))
    fold[] += c;                        // skin meets the trunk plane (not a base line from O)
  EndIf
  If (bb[4] > 0.01 && bb[5] < tol && bb[0] > -tol && bb[3] > 0.001 && bb[3] < a * Sin(aL) + tol)
    sutureLeft[] += c;
  EndIf
  If (bb[4] > 0.01 && bb[5] < tol && bb[3] < tol && bb[0] < -0.001 && bb[0] > -a * Sin(aR) - tol)
    sutureRight[] += c;
  EndIf
EndFor
apex[] = Point In BoundingBox{-tol, h - tol, -tol, tol, h + tol, tol};

Physical Volume("all") = {body[]};
Physical Surface("skin") = {skin[]};
Physical Surface("back") = {back[]};
Physical Surface("rearLeft") = {rearLeft[]};
Physical Surface("rearRight") = {rearRight[]};
Physical Surface("chassaignac") = {back[], rearLeft[], rearRight[]};
Physical Surface("cutLeft") = {cutLeft[]};
Physical Surface("cutRight") = {cutRight[]};
Physical Surface("cutFaces") = {cutLeft[], cutRight[]};
Physical Curve("axis") = {axis[]};
Physical Curve("sutureLeft") = {sutureLeft[]};
Physical Curve("sutureRight") = {sutureRight[]};
Physical Curve("fold") = {fold[]};
Physical Point("apex") = {apex[]};

// Element size: lc (m), and lcLeft for x > 0 (the side of the left cut face); unequal sizes give truly
// non-matching halves (different node counts on the two cut faces and suture lines), e.g.
//   gmsh -3 -format msh41 -setnumber lc 0.012 -setnumber lcLeft 0.006 breast_symmetric.geo \
//     -o breast_nonmatching.msh   (2595 nodes; cut faces 320 and 101 triangles, suture lines 21
//     and 11 edges: tests/references/reduction_nonmatching_gmsh.ref)
If (!Exists(lc))
  lc = 0.016;
EndIf
If (!Exists(lcLeft))
  lcLeft = lc;
EndIf
If (lcLeft == lc)
  Mesh.CharacteristicLengthMax = lc;
  Mesh.CharacteristicLengthMin = 0.625 * lc;
Else
  Field[1] = Box;
  Field[1].XMin = 0; Field[1].XMax = 1; Field[1].YMin = -1; Field[1].YMax = 1;
  Field[1].ZMin = -1; Field[1].ZMax = 1;
  Field[1].VIn = lcLeft; Field[1].VOut = lc;
  Background Field = 1;
  Mesh.CharacteristicLengthFromPoints = 0;
  Mesh.CharacteristicLengthExtendFromBoundary = 0;
  Mesh.CharacteristicLengthMin = 0.625 * (lc < lcLeft ? lc : lcLeft);
  Mesh.CharacteristicLengthMax = (lc > lcLeft ? lc : lcLeft);
EndIf
Mesh.Optimize = 1;
