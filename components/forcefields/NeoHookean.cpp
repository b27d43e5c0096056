#include "components/forcefields/NeoHookean.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Dense>

namespace sutura {

namespace {

using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat43 = Eigen::Matrix<double, 4, 3>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

// Shape-function gradients in the rest frame: dF/dx_a = d(a, :) (F = Σ_a x_a d(a, :)).
inline Mat43 shapeGradients(const Mat3& dmInv) {
  Mat43 d;
  d.bottomRows<3>() = dmInv;
  d.row(0) = -dmInv.colwise().sum();
  return d;
}

std::vector<int> allTetrahedra(const TetMesh& mesh) {
  std::vector<int> tets(mesh.tetCount());
  std::iota(tets.begin(), tets.end(), 0);
  return tets;
}

}  // namespace

LameParameters lameFromYoungPoisson(double youngModulus, double poissonRatio) {
  assert(std::isfinite(youngModulus) && youngModulus > 0);
  assert(std::isfinite(poissonRatio) && poissonRatio > -1.0 && poissonRatio < 0.5);
  LameParameters p;
  p.mu = youngModulus / (2.0 * (1.0 + poissonRatio));
  p.lambda = youngModulus * poissonRatio / ((1.0 + poissonRatio) * (1.0 - 2.0 * poissonRatio));
  return p;
}

NeoHookeanTerm::NeoHookeanTerm(const TetMesh& rest, double mu, double lambda)
    : NeoHookeanTerm(rest, mu, lambda, allTetrahedra(rest)) {}

NeoHookeanTerm::NeoHookeanTerm(const TetMesh& rest, double mu, double lambda, std::vector<int> tets)
    : mu_(mu), lambda_(lambda), meshTet_(std::move(tets)) {
  assert(std::isfinite(mu) && mu > 0 && std::isfinite(lambda) && lambda >= 0);
  const int count = static_cast<int>(meshTet_.size());
  nodes_.resize(count);
  dmInv_.resize(count);
  volume_.resize(count);
  for (int e = 0; e < count; ++e) {
    const int t = meshTet_[e];
    assert(t >= 0 && t < rest.tetCount());
    const auto& tet = rest.tets[t];
    nodes_[e] = tet;
    Mat3 dm;
    for (int k = 0; k < 3; ++k) dm.col(k) = rest.points.col(tet[k + 1]) - rest.points.col(tet[0]);
    const double det = dm.determinant();
    assert(det > 0 && std::isfinite(det));
    volume_[e] = det / 6.0;
    Eigen::Map<Mat3>(dmInv_[e].data()) = dm.inverse();
  }
}

double NeoHookeanTerm::density(double mu, double lambda, const double* F3x3ColumnMajor) {
  const Eigen::Map<const Mat3> F(F3x3ColumnMajor);
  const double J = F.determinant();
  if (!(J > 0) || !std::isfinite(J)) return std::numeric_limits<double>::infinity();
  return 0.5 * mu * (F.squaredNorm() - 3.0 - 2.0 * std::log(J)) + 0.5 * lambda * (J - 1.0) * (J - 1.0);
}

double NeoHookeanTerm::elementJacobian(int e, const double* xe) const {
  const Eigen::Map<const Mat34> x(xe);
  const Eigen::Map<const Mat3> dmInv(dmInv_[e].data());
  Mat3 ds;
  for (int k = 0; k < 3; ++k) ds.col(k) = x.col(k + 1) - x.col(0);
  const double J = (ds * dmInv).determinant();
  return std::isfinite(J) ? J : -std::numeric_limits<double>::infinity();
}

bool NeoHookeanTerm::evaluateElement(int e, const double* xe, double& value, double* grad,
                                     double* hess) const {
  const Eigen::Map<const Mat34> x(xe);
  const Eigen::Map<const Mat3> dmInv(dmInv_[e].data());
  Mat3 ds;
  for (int k = 0; k < 3; ++k) ds.col(k) = x.col(k + 1) - x.col(0);
  const Mat3 F = ds * dmInv;
  const double J = F.determinant();
  // `!(J > 0)` also catches NaN from non-finite input.
  if (!(J > 0) || !std::isfinite(J)) return false;
  const double V = volume_[e];
  const double logJ = std::log(J);
  value = V * (0.5 * mu_ * (F.squaredNorm() - 3.0 - 2.0 * logJ) + 0.5 * lambda_ * (J - 1.0) * (J - 1.0));
  if (!grad && !hess) return true;

  // Cofactor g = ∂J/∂F = J F⁻ᵀ, written with cross products (no division).
  Mat3 g;
  g.col(0) = F.col(1).cross(F.col(2));
  g.col(1) = F.col(2).cross(F.col(0));
  g.col(2) = F.col(0).cross(F.col(1));
  // ψ(J) = −μ ln J + λ/2 (J − 1)²: the volumetric part of W as a function of J.
  const double dpsi = lambda_ * (J - 1.0) - mu_ / J;
  const Mat43 d = shapeGradients(dmInv);

  if (grad) {
    const Mat3 P = mu_ * F + dpsi * g;  // first Piola stress
    Eigen::Map<Mat34> gradMap(grad);
    gradMap.noalias() = V * P * d.transpose();
  }
  if (hess) {
    // A = ∂²W/∂F² on vec(F) (column-major): μ I + ψ'' vec(g) vec(g)ᵀ + ψ' ∂²J/∂F².
    const double ddpsi = lambda_ + mu_ / (J * J);
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> vg(g.data());
    Mat9 A = ddpsi * vg * vg.transpose();
    A.diagonal().array() += mu_;
    const Mat3 s0 = dpsi * skew(F.col(0)), s1 = dpsi * skew(F.col(1)), s2 = dpsi * skew(F.col(2));
    // ∂g_p/∂f_q: block (p, q) of ∂²J/∂F²; skew blocks, so A stays exactly symmetric.
    A.block<3, 3>(0, 3) -= s2;
    A.block<3, 3>(0, 6) += s1;
    A.block<3, 3>(3, 0) += s2;
    A.block<3, 3>(3, 6) -= s0;
    A.block<3, 3>(6, 0) -= s1;
    A.block<3, 3>(6, 3) += s0;
    // Pull back to nodes: H(3a+i, 3b+k) = V Σ_jl d(a,j) d(b,l) A(i+3j, k+3l).
    Eigen::Matrix<double, 9, 12> T;
    for (int b = 0; b < 4; ++b)
      for (int k = 0; k < 3; ++k)
        T.col(3 * b + k) = d(b, 0) * A.col(k) + d(b, 1) * A.col(k + 3) + d(b, 2) * A.col(k + 6);
    Eigen::Map<Mat12> H(hess);
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i)
        H.col(3 * a + i) =
            V * (d(a, 0) * T.row(i) + d(a, 1) * T.row(i + 3) + d(a, 2) * T.row(i + 6)).transpose();
    // Exact symmetry (the two triangles are rounded differently otherwise).
    for (int c = 0; c < 12; ++c)
      for (int r = c + 1; r < 12; ++r) H(r, c) = H(c, r);
  }
  return true;
}

}  // namespace sutura
