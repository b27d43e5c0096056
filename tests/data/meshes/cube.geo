// Unit cube [0,1]^3 with named physical groups of every dimension, for the Gmsh reader
// tests. Regenerate the committed meshes with:
//   gmsh -3 -format msh41 cube.geo -o cube_msh41.msh
//   gmsh -3 -format msh22 cube.geo -o cube_msh22.msh
h = 0.5;
Point(1) = {0, 0, 0, h}; Point(2) = {1, 0, 0, h}; Point(3) = {1, 1, 0, h}; Point(4) = {0, 1, 0, h};
Point(5) = {0, 0, 1, h}; Point(6) = {1, 0, 1, h}; Point(7) = {1, 1, 1, h}; Point(8) = {0, 1, 1, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};   // bottom z = 0
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 5};   // top z = 1
Line(9) = {1, 5}; Line(10) = {2, 6}; Line(11) = {3, 7}; Line(12) = {4, 8};
Curve Loop(1) = {1, 2, 3, 4};    Plane Surface(1) = {1};   // zmin
Curve Loop(2) = {5, 6, 7, 8};    Plane Surface(2) = {2};   // zmax
Curve Loop(3) = {1, 10, -5, -9}; Plane Surface(3) = {3};   // ymin
Curve Loop(4) = {2, 11, -6, -10}; Plane Surface(4) = {4};  // xmax
Curve Loop(5) = {3, 12, -7, -11}; Plane Surface(5) = {5};  // ymax
Curve Loop(6) = {4, 9, -8, -12}; Plane Surface(6) = {6};   // xmin
Surface Loop(1) = {1, 2, 3, 4, 5, 6};
Volume(1) = {1};
Physical Volume("body") = {1};
Physical Surface("zmin") = {1};
Physical Surface("zmax") = {2};
Physical Surface("sides") = {3, 4, 5, 6};
// Bottom rim listed out of order and against its direction: the reader must chain it.
Physical Curve("bottomRim") = {3, -1, 4, 2};
// Open path from (0,0,0) up to (0,0,1) then along the top to (1,0,1).
Physical Curve("hook") = {5, 9};
Physical Point("origin") = {1};
Physical Point("topCorners") = {5, 6, 7, 8};
