// A bad mesh for the region checks: two unit boxes side by side but not fragmented, so the
// face between them is meshed twice with distinct nodes at the same positions (the body is
// two bodies that merely touch).
//   gmsh -3 -format msh41 duplicate_nodes.geo -o duplicate_nodes.msh
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0, 0, 1, 1, 1};
Physical Volume("all") = {1, 2};
Mesh.CharacteristicLengthMin = 0.5;
Mesh.CharacteristicLengthMax = 0.5;
