#include "components/forcefields/RelaxedSkinMembrane.h"

#include <cassert>
#include <cmath>

#include <Eigen/Dense>

namespace sutura {

namespace {

// Principal stretches count as equal when c2 − c1 <= this times c1 + c2 (see evaluateElement).
constexpr double kEqualStretches = 1e-6;

using Mat32 = Eigen::Matrix<double, 3, 2>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

// A function of the invariants I = tr C = |F|² and J = sqrt(det C) = |f0 × f1|, with its
// first and second partial derivatives.
struct InvariantDerivatives {
  double value = 0, dI = 0, dJ = 0, dII = 0, dIJ = 0, dJJ = 0;
};

}  // namespace

RelaxedSkinMembraneTerm::RelaxedSkinMembraneTerm(const TetMesh& rest,
                                                 std::vector<std::array<int, 3>> triangles, double mu,
                                                 double lambda)
    : exact_(rest, triangles, mu, lambda), mu_(mu), lambda_(lambda) {
  dmInv_.resize(triangles.size());
  for (size_t e = 0; e < triangles.size(); ++e) {
    const auto& tri = triangles[e];
    const Vec3 e1 = rest.points.col(tri[1]) - rest.points.col(tri[0]);
    const Vec3 e2 = rest.points.col(tri[2]) - rest.points.col(tri[0]);
    const Vec3 normal = e1.cross(e2);
    const double len1 = e1.norm(), twiceArea = normal.norm();
    const Vec3 t1 = e1 / len1;
    const Vec3 t2 = normal.cross(e1) / (twiceArea * len1);
    Mat2 dm;
    dm << len1, e2.dot(t1), 0.0, e2.dot(t2);
    Eigen::Map<Mat2>(dmInv_[e].data()) = dm.inverse();
  }
}

double RelaxedSkinMembraneTerm::naturalWidth(double lambda2) const {
  const double a = mu_ + lambda_ * lambda2 * lambda2, b = lambda_ * lambda2;
  return (b + std::sqrt(b * b + 4.0 * a * mu_)) / (2.0 * a);
}

MembraneRegime RelaxedSkinMembraneTerm::regime(double lambda1, double lambda2) const {
  if (lambda2 <= 1.0) return MembraneRegime::Slack;
  return lambda1 < naturalWidth(lambda2) ? MembraneRegime::Wrinkled : MembraneRegime::Taut;
}

bool RelaxedSkinMembraneTerm::evaluateElement(int e, const double* xe, double& value, double* grad,
                                              double* hess) const {
  const Eigen::Map<const Mat3> x(xe);
  const Eigen::Map<const Mat2> dmInv(dmInv_[e].data());
  Mat32 ds;
  ds.col(0) = x.col(1) - x.col(0);
  ds.col(1) = x.col(2) - x.col(0);
  const Mat32 F = ds * dmInv;
  const Vec3 n = F.col(0).cross(F.col(1));
  const double J = n.norm(), I = F.squaredNorm();
  if (!(J > 0) || !std::isfinite(J) || !std::isfinite(I)) return false;
  // Eigenvalues of C: c1 <= c2, D = c2 − c1 = sqrt(I² − 4J²).
  const double D = std::sqrt(std::max(I * I - 4.0 * J * J, 0.0));
  // Equal stretches to within 1e-6 (the rest shape, for one): D is then mostly rounding (the
  // square root of a difference of nearly equal numbers, 1e-8 for equal stretches), and so
  // would be λ1, λ2 and the regime, and the wrinkled Hessian (1/D³ terms that cancel) would
  // be noise. Wrinkling needs λ1 < ν(λ2) < 1 < λ2, far from equal stretches unless
  // both are within D of 1, where the three regimes meet and W, ∇W are 0 in all of them:
  // such a triangle is taut unless its area has shrunk beyond rounding (J < 1 − 1e-9:
  // slack). Energy and gradient move by O(D²) and O(D) there, below what a solve resolves.
  if (D <= kEqualStretches * I) {
    if (J < 1.0 - 1e-9) {
      value = 0;
      if (grad) Eigen::Map<Eigen::VectorXd>(grad, 9).setZero();
      if (hess) Eigen::Map<Eigen::MatrixXd>(hess, 9, 9).setZero();
      return true;
    }
    return exact_.evaluateElement(e, xe, value, grad, hess);
  }
  const double c2 = 0.5 * (I + D), c1 = J * J / c2;
  const double l1 = std::sqrt(c1), l2 = std::sqrt(c2);
  const MembraneRegime r = regime(l1, l2);
  if (r == MembraneRegime::Taut) return exact_.evaluateElement(e, xe, value, grad, hess);
  const int dofs = 9;
  if (r == MembraneRegime::Slack) {
    value = 0;
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, dofs).setZero();
    if (hess) Eigen::Map<Eigen::MatrixXd>(hess, dofs, dofs).setZero();
    return true;
  }

  // Wrinkled: W(ν(λ2), λ2) as a function h of c2 = λ2², then of (I, J) through c2.
  const double nu = naturalWidth(l2);
  const double g = nu * l2 - 1.0;
  const double W =
      0.5 * mu_ * (nu * nu + c2 - 2.0 - 2.0 * std::log(nu) - 2.0 * std::log(l2)) + 0.5 * lambda_ * g * g;
  const double W2 = mu_ * (l2 - 1.0 / l2) + lambda_ * g * nu;
  const double W11 = mu_ * (1.0 + 1.0 / (nu * nu)) + lambda_ * c2;
  const double W22 = mu_ * (1.0 + 1.0 / c2) + lambda_ * nu * nu;
  const double W12 = lambda_ * (2.0 * nu * l2 - 1.0);
  const double dW2 = W22 - W12 * W12 / W11;             // d(W2)/dλ2 along the natural width
  const double h1 = W2 / (2.0 * l2);                    // dh/dc2
  const double h2 = (dW2 * l2 - W2) / (4.0 * c2 * l2);  // d²h/dc2²
  // c2(I, J) = (I + D)/2 and its derivatives (D > 0 here: λ1 < ν(λ2) < 1 < λ2).
  const double c2I = c2 / D, c2J = -2.0 * J / D;
  const double D3 = D * D * D;
  const double c2II = -2.0 * J * J / D3, c2IJ = 2.0 * J * I / D3, c2JJ = -2.0 / D - 8.0 * J * J / D3;
  InvariantDerivatives w;
  w.value = W;
  w.dI = h1 * c2I;
  w.dJ = h1 * c2J;
  w.dII = h2 * c2I * c2I + h1 * c2II;
  w.dIJ = h2 * c2I * c2J + h1 * c2IJ;
  w.dJJ = h2 * c2J * c2J + h1 * c2JJ;

  const double A = exact_.restArea(e);
  value = A * w.value;
  if (!grad && !hess) return true;
  const Vec3 nh = n / J;
  Vec6 f;  // F as a vector (column-major): ∂I/∂F = 2 f
  f.head<3>() = F.col(0);
  f.tail<3>() = F.col(1);
  Vec6 dJ;  // ∂J/∂f0 = f1 × n̂, ∂J/∂f1 = n̂ × f0
  dJ.head<3>() = F.col(1).cross(nh);
  dJ.tail<3>() = nh.cross(F.col(0));
  Eigen::Matrix<double, 3, 2> d;  // shape-function gradients: F = Σ_a x_a d(a, :)
  d.bottomRows<2>() = dmInv;
  d.row(0) = -dmInv.colwise().sum();
  if (grad) {
    const Vec6 P = 2.0 * w.dI * f + w.dJ * dJ;
    Eigen::Map<Mat3> gradMap(grad);
    gradMap.noalias() = A * (P.head<3>() * d.col(0).transpose() + P.tail<3>() * d.col(1).transpose());
  }
  if (hess) {
    // ∂²J/∂F² as in SkinMembraneTerm.
    Eigen::Matrix<double, 3, 6> N;
    N.leftCols<3>() = -skew(F.col(1));
    N.rightCols<3>() = skew(F.col(0));
    Mat6 d2J = N.transpose() * ((Mat3::Identity() - nh * nh.transpose()) / J) * N;
    const Mat3 sn = skew(nh);
    d2J.block<3, 3>(0, 3) -= sn;
    d2J.block<3, 3>(3, 0) += sn;
    const Vec6 dI = 2.0 * f;
    Mat6 Aff = w.dII * dI * dI.transpose() + w.dIJ * (dI * dJ.transpose() + dJ * dI.transpose()) +
               w.dJJ * dJ * dJ.transpose() + w.dJ * d2J;
    Aff.diagonal().array() += 2.0 * w.dI;
    Eigen::Map<Mat9> H(hess);
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 3; ++i)
        for (int b = 0; b < 3; ++b)
          for (int k = 0; k < 3; ++k)
            H(3 * a + i, 3 * b + k) = A * (d(a, 0) * (d(b, 0) * Aff(i, k) + d(b, 1) * Aff(i, k + 3)) +
                                           d(a, 1) * (d(b, 0) * Aff(i + 3, k) + d(b, 1) * Aff(i + 3, k + 3)));
  }
  return true;
}

}  // namespace sutura
