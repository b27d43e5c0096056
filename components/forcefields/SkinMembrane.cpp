#include "components/forcefields/SkinMembrane.h"

#include <cassert>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace sutura {

namespace {

using Mat32 = Eigen::Matrix<double, 3, 2>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

}  // namespace

LameParameters membraneLameFromYoungPoisson(double youngModulus, double poissonRatio, double thickness) {
  assert(std::isfinite(youngModulus) && youngModulus > 0 && std::isfinite(thickness) && thickness > 0);
  assert(std::isfinite(poissonRatio) && poissonRatio > -1.0 && poissonRatio <= 0.5);
  LameParameters p;
  p.mu = youngModulus * thickness / (2.0 * (1.0 + poissonRatio));
  p.lambda = youngModulus * thickness * poissonRatio / (1.0 - poissonRatio * poissonRatio);
  return p;
}

SkinMembraneTerm::SkinMembraneTerm(const TetMesh& rest, std::vector<std::array<int, 3>> triangles, double mu,
                                   double lambda)
    : mu_(mu), lambda_(lambda), nodes_(std::move(triangles)) {
  assert(std::isfinite(mu) && mu > 0 && std::isfinite(lambda) && lambda >= 0);
  const int count = static_cast<int>(nodes_.size());
  dmInv_.resize(count);
  area_.resize(count);
  for (int e = 0; e < count; ++e) {
    const auto& tri = nodes_[e];
    for ([[maybe_unused]] int n : tri) assert(n >= 0 && n < rest.nodeCount());
    const Vec3 e1 = rest.points.col(tri[1]) - rest.points.col(tri[0]);
    const Vec3 e2 = rest.points.col(tri[2]) - rest.points.col(tri[0]);
    const Vec3 normal = e1.cross(e2);
    const double len1 = e1.norm(), twiceArea = normal.norm();
    assert(twiceArea > 0 && std::isfinite(twiceArea));
    // Orthonormal frame (t1, t2) of the rest triangle; Dm = rest edges in that frame.
    const Vec3 t1 = e1 / len1;
    const Vec3 t2 = normal.cross(e1) / (twiceArea * len1);
    Mat2 dm;
    dm << len1, e2.dot(t1), 0.0, e2.dot(t2);
    area_[e] = 0.5 * twiceArea;
    Eigen::Map<Mat2>(dmInv_[e].data()) = dm.inverse();
  }
}

double SkinMembraneTerm::density(double mu, double lambda, const double* C2x2ColumnMajor) {
  const Eigen::Map<const Mat2> C(C2x2ColumnMajor);
  const double detC = C.determinant();
  if (!(detC > 0) || !std::isfinite(detC)) return std::numeric_limits<double>::infinity();
  const double J = std::sqrt(detC);
  return 0.5 * mu * (C.trace() - 2.0 - std::log(detC)) + 0.5 * lambda * (J - 1.0) * (J - 1.0);
}

double SkinMembraneTerm::elementJacobian(int e, const double* xe) const {
  const Eigen::Map<const Mat3> x(xe);
  const Eigen::Map<const Mat2> dmInv(dmInv_[e].data());
  Mat32 ds;
  ds.col(0) = x.col(1) - x.col(0);
  ds.col(1) = x.col(2) - x.col(0);
  const Mat32 F = ds * dmInv;
  const double J = F.col(0).cross(F.col(1)).norm();
  return std::isfinite(J) ? J : -std::numeric_limits<double>::infinity();
}

bool SkinMembraneTerm::evaluateElement(int e, const double* xe, double& value, double* grad,
                                       double* hess) const {
  const Eigen::Map<const Mat3> x(xe);
  const Eigen::Map<const Mat2> dmInv(dmInv_[e].data());
  Mat32 ds;
  ds.col(0) = x.col(1) - x.col(0);
  ds.col(1) = x.col(2) - x.col(0);
  const Mat32 F = ds * dmInv;
  // det C = |f0 × f1|²: J = |n| is the area ratio.
  const Vec3 n = F.col(0).cross(F.col(1));
  const double detC = n.squaredNorm();
  if (!(detC > 0) || !std::isfinite(detC)) return false;
  const double J = std::sqrt(detC);
  const double A = area_[e];
  value = A * (0.5 * mu_ * (F.squaredNorm() - 2.0 - std::log(detC)) + 0.5 * lambda_ * (J - 1.0) * (J - 1.0));
  if (!grad && !hess) return true;

  // W = μs/2 (|F|² − 2) + ψ(J), ψ(J) = −μs ln J + λs/2 (J − 1)².
  const double dpsi = lambda_ * (J - 1.0) - mu_ / J;
  const Vec3 nh = n / J;
  // ∂J/∂f0 = f1 × n̂, ∂J/∂f1 = n̂ × f0.
  Eigen::Matrix<double, 6, 1> dJ;
  dJ.head<3>() = F.col(1).cross(nh);
  dJ.tail<3>() = nh.cross(F.col(0));
  // Shape-function gradients: F = Σ_a x_a d(a, :).
  Eigen::Matrix<double, 3, 2> d;
  d.bottomRows<2>() = dmInv;
  d.row(0) = -dmInv.colwise().sum();

  if (grad) {
    Mat32 P = mu_ * F;
    P.col(0) += dpsi * dJ.head<3>();
    P.col(1) += dpsi * dJ.tail<3>();
    Eigen::Map<Mat3> gradMap(grad);
    gradMap.noalias() = A * P * d.transpose();
  }
  if (hess) {
    // ∂²J/∂F² = Nᵀ (I − n̂n̂ᵀ) N / J + [[0, −[n̂]×], [[n̂]×, 0]],  N = [−[f1]×, [f0]×] = ∂n/∂F.
    Eigen::Matrix<double, 3, 6> N;
    N.leftCols<3>() = -skew(F.col(1));
    N.rightCols<3>() = skew(F.col(0));
    const Mat3 proj = (Mat3::Identity() - nh * nh.transpose()) / J;
    Mat6 d2J = N.transpose() * proj * N;
    const Mat3 sn = skew(nh);
    d2J.block<3, 3>(0, 3) -= sn;
    d2J.block<3, 3>(3, 0) += sn;
    const double ddpsi = lambda_ + mu_ / (J * J);
    Mat6 Aff = ddpsi * dJ * dJ.transpose() + dpsi * d2J;
    Aff.diagonal().array() += mu_;
    // Pull back: H(3a+i, 3b+k) = A Σ_jl d(a,j) d(b,l) Aff(i+3j, k+3l).
    Eigen::Matrix<double, 6, 9> T;
    for (int b = 0; b < 3; ++b)
      for (int k = 0; k < 3; ++k) T.col(3 * b + k) = d(b, 0) * Aff.col(k) + d(b, 1) * Aff.col(k + 3);
    Eigen::Map<Mat9> H(hess);
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 3; ++i)
        H.col(3 * a + i) = A * (d(a, 0) * T.row(i) + d(a, 1) * T.row(i + 3)).transpose();
    for (int c = 0; c < 9; ++c)
      for (int r = c + 1; r < 9; ++r) H(r, c) = H(c, r);
  }
  return true;
}

}  // namespace sutura
