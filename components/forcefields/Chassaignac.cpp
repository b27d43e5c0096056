#include "components/forcefields/Chassaignac.h"

#include <cassert>
#include <cmath>

#include <Eigen/Dense>

namespace sutura {

ChassaignacTerm::ChassaignacTerm(const TetMesh& rest, std::vector<std::array<int, 3>> triangles,
                                 double coefficient, double epsilon)
    : coefficient_(coefficient), epsilon_(epsilon), nodes_(std::move(triangles)) {
  assert(std::isfinite(coefficient) && coefficient >= 0 && std::isfinite(epsilon) && epsilon > 0);
  const int count = static_cast<int>(nodes_.size());
  restPositions_.resize(count);
  area_.resize(count);
  for (int e = 0; e < count; ++e) {
    const auto& tri = nodes_[e];
    for ([[maybe_unused]] int n : tri) assert(n >= 0 && n < rest.nodeCount());
    for (int a = 0; a < 3; ++a) Eigen::Map<Vec3>(restPositions_[e].data() + 3 * a) = rest.points.col(tri[a]);
    const Vec3 e1 = rest.points.col(tri[1]) - rest.points.col(tri[0]);
    const Vec3 e2 = rest.points.col(tri[2]) - rest.points.col(tri[0]);
    const double twiceArea = e1.cross(e2).norm();
    assert(twiceArea > 0 && std::isfinite(twiceArea));
    area_[e] = 0.5 * twiceArea;
  }
}

bool ChassaignacTerm::evaluateElement(int e, const double* xe, double& value, double* grad,
                                      double* hess) const {
  const double w = area_[e] / 3.0 * coefficient_;  // weight of each node's φ
  const double eps2 = epsilon_ * epsilon_;
  if (hess) Eigen::Map<Eigen::Matrix<double, 9, 9>>(hess).setZero();
  value = 0;
  for (int a = 0; a < 3; ++a) {
    const Vec3 u =
        Eigen::Map<const Vec3>(xe + 3 * a) - Eigen::Map<const Vec3>(restPositions_[e].data() + 3 * a);
    const double u2 = u.squaredNorm();
    const double s = std::sqrt(u2 + eps2);
    // φ = s − ε written as |u|²/(s + ε): no cancellation when |u| << ε.
    value += w * u2 / (s + epsilon_);
    if (grad) Eigen::Map<Vec3>(grad + 3 * a) = (w / s) * u;
    if (hess) {
      // ∇²φ = (I − u uᵀ / s²) / s.
      Eigen::Map<Eigen::Matrix<double, 9, 9>> H(hess);
      H.block<3, 3>(3 * a, 3 * a) = (w / s) * (Mat3::Identity() - (u * u.transpose()) / (s * s));
    }
  }
  return std::isfinite(value);
}

}  // namespace sutura
