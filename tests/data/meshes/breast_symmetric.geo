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

// Regions by bounding boxes.
back[] = Surface In BoundingBox{-1, -tol, -1, 1, tol, 1};
cutLeft[] = Surface In BoundingBox{-tol, -tol, -1, 1, 1, tol};
cutRight[] = Surface In BoundingBox{-1, -tol, -1, tol, 1, tol};
all[] = Surface{:};
skin[] = {};
For i In {0 : #all[] - 1}
  s = all[i];
  If (s != back[0] && s != cutLeft[0] && s != cutRight[0])
    skin[] += s;
  EndIf
EndFor
axis[] = Curve In BoundingBox{-tol, -tol, -tol, tol, 1, tol};
sutureLeft[] = {};
sutureRight[] = {};
fold[] = {};
curves[] = Curve{:};
For i In {0 : #curves[] - 1}
  c = curves[i];
  bb[] = BoundingBox Curve{c};  // xmin ymin zmin xmax ymax zmax
  If (bb[4] < tol && bb[5] > 0.01)
    fold[] += c;
  EndIf
  If (bb[4] > 0.01 && bb[5] < tol && bb[0] > -tol && bb[3] > 0.001)
    sutureLeft[] += c;
  EndIf
  If (bb[4] > 0.01 && bb[5] < tol && bb[3] < tol && bb[0] < -0.001)
    sutureRight[] += c;
  EndIf
EndFor
apex[] = Point In BoundingBox{-tol, h - tol, -tol, tol, h + tol, tol};

Physical Volume("all") = {20};
Physical Surface("skin") = {skin[]};
Physical Surface("back") = {back[]};
Physical Surface("chassaignac") = {back[]};
Physical Surface("cutLeft") = {cutLeft[]};
Physical Surface("cutRight") = {cutRight[]};
Physical Surface("cutFaces") = {cutLeft[], cutRight[]};
Physical Curve("axis") = {axis[]};
Physical Curve("sutureLeft") = {sutureLeft[]};
Physical Curve("sutureRight") = {sutureRight[]};
Physical Curve("fold") = {fold[]};
Physical Point("apex") = {apex[]};

Mesh.CharacteristicLengthMax = 0.016;
Mesh.CharacteristicLengthMin = 0.01;
Mesh.Optimize = 1;
Mesh.OptimizeNetgen = 1;
