#pragma once
// Compares a nodal field of a coarse mesh with the same field of a fine mesh of the same
// body: the fine field is interpolated (linear in each tetrahedron) at the coarse mesh's
// rest nodes. Nodes outside the fine mesh (a coarse node on the curved skin lies outside the
// fine mesh's flat facets) take the nearest tetrahedron's clamped barycentric weights.
#include "framework/mechanics/TetMesh.h"

namespace sutura::study {

struct FieldDifference {
  double maxDifference = 0;     // max over coarse nodes of |u_coarse - u_fine(X)|, m
  double rmsDifference = 0;     // root mean square of the same, m
  double maxFineMagnitude = 0;  // max |u_fine| over the fine nodes, m (the scale)
};

// `coarseField` and `fineField` are 3N vectors on the nodes of the two meshes.
FieldDifference compareFields(const TetMesh& coarse, const Vector& coarseField, const TetMesh& fine,
                              const Vector& fineField);

}  // namespace sutura::study
