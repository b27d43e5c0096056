#pragma once
// Per-element checks shared by TetMesh::validate() and the file readers (which add the
// file and line to the message).
#include <optional>
#include <string>

#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

// Relative size below which a tetrahedron counts as degenerate: 6 V / L_max^3, where
// L_max is its longest edge (0.707 for a regular tetrahedron).
inline constexpr double kDegenerateShapeTolerance = 1e-10;

// Why tetrahedron t cannot be used (node index out of range, repeated node, inverted,
// degenerate), or nothing when it is fine.
std::optional<std::string> tetDefect(const TetMesh& mesh, int t);

}  // namespace sutura::mesh
