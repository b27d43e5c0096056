// The pre-operative breast of the paper scenes as a Gmsh geometry with the region names of
// <BreastGeometry> (docs/model.md), for the Gmsh mesh family of `sutura-study families`:
// sphere R centred at (0, -d, 0), kept y >= 0, minus the frontal wedge -aL < phi < aR
// around the y axis (phi from -z, positive towards -x), and the base sectors released
// next to each cut face (beta wide: phi in [aR, aR + beta] is rearRight, [-aL - beta, -aL]
// rearLeft), split off by half-planes through the y axis. Lengths in metres.
// Included by the scene files beside it, which set aLdeg, aRdeg, betaDeg; the mesh size h
// (m) comes from the command line:  gmsh -3 -setnumber h 0.008 reduction_symmetric.geo
// Faces are classified over CombinedBoundary (the outer boundary of the fragments: the
// half-planes inside the body are internal faces, never skin).
SetFactory("OpenCASCADE");
If (!Exists(h))
  h = 0.016;
EndIf
R = 0.09; d = 0.02; aL = aLdeg * Pi / 180; aR = aRdeg * Pi / 180; hh = R - d; a = Sqrt(R^2 - d^2);
beta = betaDeg * Pi / 180;
tol = 1e-6;

Sphere(1) = {0, -d, 0, R};
Box(2) = {-1, 0, -1, 2, 1, 2};
BooleanIntersection(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
// The wedge: a prism over the triangle (axis, far point at phi = -aL, far point at +aR).
L = 0.5;
Point(101) = {0, -0.1, 0};
Point(102) = {L * Sin(aL), -0.1, -L * Cos(aL)};     // phi = -aL: (-sin(-aL), ., -cos(-aL))
Point(103) = {-L * Sin(aR), -0.1, -L * Cos(aR)};    // phi = +aR
Line(101) = {101, 102}; Line(102) = {102, 103}; Line(103) = {103, 101};
Curve Loop(101) = {101, 102, 103};
Plane Surface(101) = {101};
wedge[] = Extrude {0, 0.3, 0} { Surface{101}; };
BooleanDifference(20) = { Volume{3}; Delete; }{ Volume{wedge[1]}; Delete; };

// Half-planes through the y axis at phi = aR + beta and phi = -(aL + beta).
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
loose[] = Surface{:};
For i In {0 : #loose[] - 1}
  bb[] = BoundingBox Surface{loose[i]};
  If (bb[1] < -tol)
    Recursive Delete { Surface{loose[i]}; }
  EndIf
EndFor

// Regions, surface by surface from their bounding boxes (xmin ymin zmin xmax ymax zmax),
// over the OUTER boundary only.
back[] = {}; rearLeft[] = {}; rearRight[] = {}; cutLeft[] = {}; cutRight[] = {}; skin[] = {};
boundary[] = Abs(CombinedBoundary{ Volume{body[]}; });
For i In {0 : #boundary[] - 1}
  s = boundary[i];
  bb[] = BoundingBox Surface{s};
  If (bb[4] < tol)                      // on the trunk plane y = 0
    If (bb[0] > -tol && bb[3] > 0.5 * a * Sin(aL + beta) + tol)
      rearLeft[] += s;                  // x >= 0 only: the sector phi in [-aL - beta, -aL]
    ElseIf (bb[3] < tol && bb[0] < -0.5 * a * Sin(aR + beta) - tol)
      rearRight[] += s;                 // x <= 0 only: phi in [aR, aR + beta]
    Else
      back[] += s;
    EndIf
  ElseIf (bb[5] < tol && bb[0] > -tol && bb[3] < a * Sin(aL) + tol && bb[1] < tol)
    cutLeft[] += s;                     // the plane phi = -aL: x in [0, a sin aL]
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
curves[] = Abs(Boundary{ Surface{skin[]}; });
For i In {0 : #curves[] - 1}
  c = curves[i];
  bb[] = BoundingBox Curve{c};
  If (bb[4] < tol && !(bb[0] < tol && bb[3] > -tol && bb[5] < tol))
    fold[] += c;                        // skin meets the trunk plane
  EndIf
  If (bb[4] > 0.01 && bb[5] < tol && bb[0] > -tol && bb[3] > 0.001 && bb[3] < a * Sin(aL) + tol)
    sutureLeft[] += c;
  EndIf
  If (bb[4] > 0.01 && bb[5] < tol && bb[3] < tol && bb[0] < -0.001 && bb[0] > -a * Sin(aR) - tol)
    sutureRight[] += c;
  EndIf
EndFor
fold[] = Unique(fold[]);
// The rear lines: where each cut face meets the trunk plane (from the axis to the rim), as
// <BreastGeometry> names them when the base sectors next to the cut faces are released.
rearLineLeft[] = {};
rearLineRight[] = {};
If (beta > 0)
  edges[] = Abs(Boundary{ Surface{cutLeft[]}; });
  For i In {0 : #edges[] - 1}
    bb[] = BoundingBox Curve{edges[i]};
    If (bb[4] < tol)
      rearLineLeft[] += edges[i];
    EndIf
  EndFor
  edges[] = Abs(Boundary{ Surface{cutRight[]}; });
  For i In {0 : #edges[] - 1}
    bb[] = BoundingBox Curve{edges[i]};
    If (bb[4] < tol)
      rearLineRight[] += edges[i];
    EndIf
  EndFor
EndIf
apex[] = Point In BoundingBox{-tol, hh - tol, -tol, tol, hh + tol, tol};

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
If (#rearLineLeft[] > 0)
  Physical Curve("rearLineLeft") = {rearLineLeft[]};
EndIf
If (#rearLineRight[] > 0)
  Physical Curve("rearLineRight") = {rearLineRight[]};
EndIf
Physical Point("apex") = {apex[]};

// Optional grading at the singular lines of the problem (-setnumber grade G, G > 1): the
// size falls linearly to h / G at the fold (skin meets trunk plane), the edges of the
// released sectors (fixed back to sliding base, cut face to base), the suture lines, the
// axis and the apex, from gradeDistance (m, default 0.02) away. Without grade: uniform.
If (!Exists(grade))
  grade = 1;
EndIf
If (!Exists(gradeDistance))
  gradeDistance = 0.02;
EndIf
If (grade > 1)
  singular[] = fold[];
  singular[] += Abs(Boundary{ Surface{rearLeft[], rearRight[]}; });
  singular[] += sutureLeft[];
  singular[] += sutureRight[];
  singular[] += axis[];
  singular[] = Unique(singular[]);
  Field[1] = Distance;
  Field[1].CurvesList = {singular[]};
  Field[1].PointsList = {apex[]};
  Field[1].NumPointsPerCurve = 200;
  Field[2] = Threshold;
  Field[2].InField = 1;
  Field[2].SizeMin = h / grade;
  Field[2].SizeMax = h;
  Field[2].DistMin = 0;
  Field[2].DistMax = gradeDistance;
  Background Field = 2;
  Mesh.MeshSizeExtendFromBoundary = 0;
  Mesh.MeshSizeFromPoints = 0;
  Mesh.MeshSizeFromCurvature = 0;
EndIf
Mesh.CharacteristicLengthMax = h;
Mesh.CharacteristicLengthMin = 0.5 * h / grade;
Mesh.Optimize = 1;
