#pragma once
// Gmsh MSH files, ASCII, format 4.1 or 2.2, to a TetMesh.
//
// - 4-node tetrahedra make the mesh; every other volume element type (hexahedra, prisms,
//   second-order tetrahedra...) is an error naming the type.
// - Physical groups become regions named by $PhysicalNames ("<kind>_<tag>", e.g.
//   "surface_3", when unnamed): dimension 3 -> Volume (tetrahedra), 2 -> Surface (3-node
//   triangles, oriented outward where they lie on the boundary), 1 -> Curve (2-node lines,
//   ordered into chains), 0 -> Points. Other element types in a physical group of lower
//   dimension are an error; lower-dimensional elements in no group are ignored.
// - Nodes used by no tetrahedron are dropped; node order otherwise follows the file.
// - TetMesh::elementIds holds the file's element ids.
// Every problem (truncated file, unreadable number, unknown node, unknown element type, no
// tetrahedra, inverted or degenerate tetrahedron) is a MeshError with file:line.
#include <string>

#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

TetMesh readGmsh(const std::string& path);
// The same from text in memory; `sourceName` stands for the file in messages.
TetMesh parseGmsh(std::string text, const std::string& sourceName);

}  // namespace sutura::mesh
