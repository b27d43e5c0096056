// The peer-benchmark cap: the pre-operative breast body of the paper scenes without its
// incisions, a sphere of radius R centred at (0, -d, 0) cut by the trunk plane y = 0 and
// kept y >= 0 (lengths in metres). Regions: "skin" (the spherical surface) and "base" (the
// disc on y = 0). The mesh size h (m) comes from the command line:
//   gmsh -3 -setnumber h 0.006 -format msh41 -o cap_h6.msh cap.geo
// h = 0.0145, 0.0064, 0.0037 give 1.8k, 19.9k and 96k tetrahedra (Gmsh 4.8.4).
SetFactory("OpenCASCADE");
If (!Exists(h))
  h = 0.012;
EndIf
R = 0.09; d = 0.02;
Sphere(1) = {0, -d, 0, R};
Box(2) = {-1, 0, -1, 2, 1, 2};
BooleanIntersection(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
tol = 1e-6;
skin[] = {}; base[] = {};
boundary[] = Abs(Boundary{ Volume{3}; });
For i In {0 : #boundary[] - 1}
  bb[] = BoundingBox Surface{boundary[i]};
  If (bb[4] < tol)
    base[] += boundary[i];
  Else
    skin[] += boundary[i];
  EndIf
EndFor
Physical Volume("all") = {3};
Physical Surface("skin") = {skin[]};
Physical Surface("base") = {base[]};
Mesh.CharacteristicLengthMin = 0.5 * h;
Mesh.CharacteristicLengthMax = h;
Mesh.Optimize = 1;
// Gmsh 4.8's default surface algorithm (Frontal-Delaunay) overlaps facets at the rim of this cap.
Mesh.Algorithm = 5;
