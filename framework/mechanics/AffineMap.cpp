#include "framework/mechanics/AffineMap.h"

#include <Eigen/SparseCholesky>
#include <stdexcept>

namespace sutura {

Vector AffineMap::reduce(const Vector& x) const {
  if (reducedSize() == 0) return Vector();
  // Normal equations: P has full column rank by construction (each unknown drives at
  // least one coordinate), so PᵀP is symmetric positive definite.
  const SparseMatrix normal = P.transpose() * P;
  Eigen::SimplicialLDLT<SparseMatrix> solver(normal);
  if (solver.info() != Eigen::Success) throw std::logic_error("AffineMap::reduce: PᵀP is singular");
  return solver.solve(P.transpose() * (x - c));
}

}  // namespace sutura
