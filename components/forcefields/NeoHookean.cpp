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
  // Shape-function gradients d_a (rows of d: F = Σ_a x_a d_aᵀ) and, per node, F d_a and
  // G_a = g d_a = ∂J/∂x_a.
  const Mat43 d = shapeGradients(dmInv);
  Vec3 da[4], Fd[4], G[4];
  for (int a = 0; a < 4; ++a) {
    da[a] = d.row(a).transpose();
    Fd[a] = F * da[a];
    G[a] = g * da[a];
  }

  if (grad) {
    // ∂E/∂x_a = V (μ F d_a + ψ' G_a): the first Piola stress times d_a.
    for (int a = 0; a < 4; ++a) Eigen::Map<Vec3>(grad + 3 * a) = V * (mu_ * Fd[a] + dpsi * G[a]);
  }
  if (hess) {
    // Closed form of the 3x3 block (a, b) of V Σ_jl d_aj d_bl ∂²W/∂F_.j∂F_.l, with
    // ∂²W/∂F² = μ I + ψ'' vec(g) vec(g)ᵀ + ψ' ∂²J/∂F² and ∂²J/∂F_ij∂F_kl = ε_ikm ε_jln F_mn:
    //   H_ab = V [ μ (d_a·d_b) I + ψ'' G_a G_bᵀ − ψ' [F (d_a × d_b)]× ].
    // The last block is antisymmetric and changes sign with (a, b), so H is symmetric: the
    // blocks b < a are the transposes of the blocks a < b.
    const double ddpsi = lambda_ + mu_ / (J * J);
    const double Vmu = V * mu_, Vddpsi = V * ddpsi, Vdpsi = V * dpsi;
    Eigen::Map<Mat12> H(hess);
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a <= b; ++a) {
        Mat3 block = Vddpsi * G[a] * G[b].transpose();
        block.diagonal().array() += Vmu * da[a].dot(da[b]);
        if (a != b) {
          const Vec3 w = Vdpsi * (F * da[a].cross(da[b]));
          // − [w]×
          block(0, 1) += w.z();
          block(1, 0) -= w.z();
          block(0, 2) -= w.y();
          block(2, 0) += w.y();
          block(1, 2) += w.x();
          block(2, 1) -= w.x();
          H.block<3, 3>(3 * a, 3 * b) = block;
          H.block<3, 3>(3 * b, 3 * a) = block.transpose();
        } else {
          // Exactly symmetric diagonal blocks ((c G_a) G_aᵀ is not rounded symmetrically).
          block(1, 0) = block(0, 1);
          block(2, 0) = block(0, 2);
          block(2, 1) = block(1, 2);
          H.block<3, 3>(3 * a, 3 * a) = block;
        }
      }
  }
  return true;
}

}  // namespace sutura
