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

Vector AffineMap::reduce(const Vector& x, const std::vector<int>& rows) const {
  if (reducedSize() == 0) return Vector();
  const Eigen::SparseMatrix<double, Eigen::RowMajor, int> byRow = P;
  std::vector<Triplet> entries;
  Vector rhs(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (Eigen::SparseMatrix<double, Eigen::RowMajor, int>::InnerIterator it(byRow, rows[i]); it; ++it)
      entries.emplace_back(static_cast<int>(i), it.col(), it.value());
    rhs[i] = x[rows[i]] - c[rows[i]];
  }
  SparseMatrix selected(static_cast<int>(rows.size()), reducedSize());
  selected.setFromTriplets(entries.begin(), entries.end());
  const SparseMatrix normal = selected.transpose() * selected;
  Eigen::SimplicialLDLT<SparseMatrix> solver(normal);
  if (solver.info() != Eigen::Success)
    throw std::logic_error("AffineMap::reduce: the selected rows do not determine X");
  return solver.solve(selected.transpose() * rhs);
}

}  // namespace sutura
