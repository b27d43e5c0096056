// A bad mesh for the region checks (tests/unit/mesh/test_region_checks.cpp): two unit
// boxes fragmented into one conforming body, and "skin" classified over Boundary{} of both
// volumes, which also returns the face between them: 14 of skin's 154 triangles lie inside.
//   gmsh -3 -format msh41 interior_skin.geo -o interior_skin.msh
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0, 0, 1, 1, 1};
BooleanFragments{ Volume{1, 2}; Delete; }{}
Physical Volume("all") = {1, 2};
Physical Surface("skin") = Abs(Boundary{ Volume{1, 2}; });
Physical Surface("outer") = Abs(CombinedBoundary{ Volume{1, 2}; });
Mesh.CharacteristicLengthMin = 0.5;
Mesh.CharacteristicLengthMax = 0.5;
