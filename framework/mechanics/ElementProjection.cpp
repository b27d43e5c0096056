#include "framework/mechanics/ElementProjection.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace sutura {

namespace {

// Relative size below which a negative eigenvalue (or LDLT pivot) is round-off.
constexpr double kRoundOff = 1e-12;

template <int M>
bool project(double* h, int m) {
  using Matrix = Eigen::Matrix<double, M, M>;
  Eigen::Map<Matrix> H(h, m, m);
  const double scale = H.diagonal().cwiseAbs().maxCoeff();
  if (!(scale > 0)) return false;
  // Cheap test first: a pivoted LDLT with no pivot below -round-off means PSD.
  const Eigen::LDLT<Matrix> ldlt(H);
  if (ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() >= -kRoundOff * scale) return false;
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(H);
  if (eigen.info() != Eigen::Success) return false;
  const auto& lambda = eigen.eigenvalues();
  if (lambda.minCoeff() >= -kRoundOff * scale) return false;
  const auto& Q = eigen.eigenvectors();
  H = Q * lambda.cwiseMax(0.0).asDiagonal() * Q.transpose();
  H = 0.5 * (H + H.transpose()).eval();  // exactly symmetric
  return true;
}

}  // namespace

bool projectPositiveSemidefinite(double* h, int m) {
  switch (m) {
    case 3:
      return project<3>(h, m);
    case 6:
      return project<6>(h, m);
    case 9:
      return project<9>(h, m);
    case 12:
      return project<12>(h, m);
    default:
      return project<Eigen::Dynamic>(h, m);
  }
}

}  // namespace sutura
