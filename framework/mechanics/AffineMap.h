#pragma once
// Constraints as one affine map from the free unknowns X to all node positions:
//   x = P X + c      (x: 3N positions, X: n unknowns)
// Built by ConstraintSet (framework/mechanics/ConstraintSet.h) from the conditions
// that constraint components declare.
#include <vector>

#include "framework/base/Types.h"

namespace sutura {

struct AffineMap {
  SparseMatrix P;  // 3N x n
  Vector c;        // 3N

  int fullSize() const { return static_cast<int>(P.rows()); }
  int reducedSize() const { return static_cast<int>(P.cols()); }
  Vector apply(const Vector& X) const { return P * X + c; }
  // X minimising |P X + c - x| (least squares): the unknowns of a guess x. Exact when x
  // already satisfies the constraints.
  Vector reduce(const Vector& x) const;
  // The same fit over the coordinates `rows` of x only (e.g. those of the nodes that own
  // unknowns, so that followers far from their masters do not drag them). The selected
  // rows must determine every unknown.
  Vector reduce(const Vector& x, const std::vector<int>& rows) const;
};

}  // namespace sutura
