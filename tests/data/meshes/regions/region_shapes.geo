// A bad mesh for the region checks: a unit box whose regions go wrong in the other ways
// the checks look for. "bottom" (z = 0) is listed facing inward (its loop turns counter-
// clockwise seen from +z, so Gmsh orients it into the box), "corner"
// is three edges meeting at one point (not a chain), "twoEdges" two disjoint edges (two
// chains), "empty" names nothing, and only "bottom" and "top" are named: four faces of the
// boundary are in no surface region. "top" is at z = 1 but with one corner lifted by 1 mm
// (two plane triangles), so it lies nearly, not exactly, on z = 1.
//   gmsh -3 -format msh41 region_shapes.geo -o region_shapes.msh
Point(1) = {0, 0, 0}; Point(2) = {1, 0, 0}; Point(3) = {1, 1, 0}; Point(4) = {0, 1, 0};
Point(5) = {0, 0, 1}; Point(6) = {1, 0, 1}; Point(7) = {1, 1, 1.001}; Point(8) = {0, 1, 1};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 5};
Line(9) = {1, 5}; Line(10) = {2, 6}; Line(11) = {3, 7}; Line(12) = {4, 8}; Line(13) = {6, 8};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};                 // bottom
Curve Loop(2) = {5, 13, 8}; Plane Surface(2) = {2};                   // top, two triangles
Curve Loop(3) = {6, 7, -13}; Plane Surface(3) = {3};
Curve Loop(4) = {1, 10, -5, -9}; Plane Surface(4) = {4};              // y = 0
Curve Loop(5) = {2, 11, -6, -10}; Plane Surface(5) = {5};             // x = 1
Curve Loop(6) = {3, 12, -7, -11}; Surface(6) = {6};                   // y = 1 (not planar)
Curve Loop(7) = {4, 9, -8, -12}; Plane Surface(7) = {7};              // x = 0
Surface Loop(1) = {1, 2, 3, 4, 5, 6, 7};
Volume(1) = {1};
Physical Volume("all") = {1};
Physical Surface("bottom") = {1};
Physical Surface("top") = {2, 3};
Physical Curve("corner") = {1, 4, 9};
Physical Curve("twoEdges") = {1, 7};
Physical Curve("empty") = {};
Mesh.CharacteristicLengthMax = 0.5;
