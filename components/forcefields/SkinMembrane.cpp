#include "components/forcefields/SkinMembrane.h"

#include <cassert>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "components/forcefields/RawVec3.h"

namespace sutura {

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
  rest_.resize(count);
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
    RestTriangle& r = rest_[e];
    Eigen::Map<Mat2>(r.dmInv) = dm.inverse();
    r.area = 0.5 * twiceArea;
    r.inverseTwiceArea = 1.0 / twiceArea;
  }
}

double SkinMembraneTerm::density(double mu, double lambda, const double* C2x2ColumnMajor) {
  const Eigen::Map<const Mat2> C(C2x2ColumnMajor);
  const double detC = C.determinant();
  if (!(detC > 0) || !std::isfinite(detC)) return std::numeric_limits<double>::infinity();
  const double J = std::sqrt(detC);
  return 0.5 * mu * (C.trace() - 2.0 - std::log(detC)) + 0.5 * lambda * (J - 1.0) * (J - 1.0);
}

namespace {

using raw::cross;
using raw::dot;

}  // namespace

double SkinMembraneTerm::elementJacobian(int e, const double* xe) const {
  const double* M = rest_[e].dmInv;
  double F[2][3], n[3];
  for (int j = 0; j < 2; ++j)
    for (int c = 0; c < 3; ++c) F[j][c] = (xe[3 + c] - xe[c]) * M[2 * j] + (xe[6 + c] - xe[c]) * M[2 * j + 1];
  cross(F[0], F[1], n);
  const double J = std::sqrt(dot(n, n));
  return std::isfinite(J) ? J : -std::numeric_limits<double>::infinity();
}

// The kernel in closed form on the deformed edges e1 = x1 − x0, e2 = x2 − x0 (no F∥, no
// general matrix product but F∥ itself). N = e1 × e2, J = |N|/(2A), n̂ = N/|N|; ∂N/∂x_a = [s_a]× with
// s_0 = e2 − e1, s_1 = −e2, s_2 = e1, so ∂J/∂x_a = g_a = (n̂ × s_a)/(2A);
// F∥ = [e1 e2] Dm⁻¹ and P_a = F∥ d_a (d_a = row a − 1 of Dm⁻¹, a = 1, 2), P_0 = −P_1 − P_2. With ψ(J) = −μ ln
// J + λ/2 (J − 1)² (W = μ/2 (|F∥|² − 2) + ψ(J)):
//   ∂E/∂x_a = A (μ P_a + ψ' g_a),
//   ∂²J/∂x_a∂x_b = [(s_a·s_b) I − s_b s_aᵀ]/(4A²J) − g_a g_bᵀ/J ∓ [n̂]×/(2A)
// (from ∂²|N|/∂N² = (I − n̂n̂ᵀ)/|N|, [u]×ᵀ[v]× = (u·v) I − v uᵀ, [s_a]×ᵀ n̂ = 2A g_a, and
// ∂²N/∂x_a∂x_b = the permutation symbol: − for (a, b) = (0,1), (1,2), (2,0), + reversed), so
//   H_ab = A [ μ (d_a·d_b) I + (ψ'' − ψ'/J) g_a g_bᵀ + ψ'/(4A²J) ((s_a·s_b) I − s_b s_aᵀ) ]
//          ∓ ψ'/2 [n̂]×.
// The last term is antisymmetric and changes sign with (a, b): H is symmetric, only the
// blocks a <= b are computed.
bool SkinMembraneTerm::evaluateElement(int e, const double* xe, double& value, double* grad,
                                       double* hess) const {
  const RestTriangle& r = rest_[e];
  double E[2][3];
  for (int c = 0; c < 3; ++c) {
    E[0][c] = xe[3 + c] - xe[c];
    E[1][c] = xe[6 + c] - xe[c];
  }
  const double* M = r.dmInv;
  double F[2][3];  // columns of F∥
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) F[j][i] = E[0][i] * M[2 * j] + E[1][i] * M[2 * j + 1];
  // J = |f0 × f1| = |e1 × e2|/(2A) from F∥ itself, not from the edges: at rest, the
  // first-order round-off of F∥ then cancels in |F∥|² − 2 − 2 ln J.
  double n[3];
  cross(F[0], F[1], n);
  const double detC = dot(n, n);
  // `!(detC > 0)` also catches NaN from non-finite input.
  if (!(detC > 0) || !std::isfinite(detC)) return false;
  const double J = std::sqrt(detC);
  double P[3][3];
  for (int a = 1; a < 3; ++a)
    for (int i = 0; i < 3; ++i) P[a][i] = F[0][i] * M[a - 1] + F[1][i] * M[a + 1];
  // |F∥|² summed as entries 0, 2, 4 and 1, 3, 5 of F∥ (column-major), the order of Eigen's
  // two-lane reduction that the former kernel used: at rest it rounds so that the energy of
  // a stress-free sheet stays below 1e-19 J (the flat-sheet test), where the plain column
  // order gives 1e-18.
  const double I1 = (F[0][0] * F[0][0] + F[0][2] * F[0][2] + F[1][1] * F[1][1]) +
                    (F[0][1] * F[0][1] + F[1][0] * F[1][0] + F[1][2] * F[1][2]);
  const double A = r.area;
  // ln det C, not 2 ln J: the rounding of the square root would not cancel at rest.
  value = A * (0.5 * mu_ * (I1 - 2.0 - std::log(detC)) + 0.5 * lambda_ * (J - 1.0) * (J - 1.0));
  if (!grad && !hess) return true;

  const double s = r.inverseTwiceArea;
  double nh[3];  // n̂ (n = f0 × f1 = N/(2A))
  for (int c = 0; c < 3; ++c) nh[c] = n[c] / J;
  double S[3][3], g[3][3];
  for (int c = 0; c < 3; ++c) {
    S[0][c] = E[1][c] - E[0][c];
    S[1][c] = -E[1][c];
    S[2][c] = E[0][c];
    P[0][c] = -(P[1][c] + P[2][c]);
  }
  for (int a = 0; a < 3; ++a) {
    cross(nh, S[a], g[a]);
    for (int c = 0; c < 3; ++c) g[a][c] *= s;
  }
  const double dpsi = lambda_ * (J - 1.0) - mu_ / J;
  if (grad) {
    const double Amu = A * mu_, Adpsi = A * dpsi;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) grad[3 * a + c] = Amu * P[a][c] + Adpsi * g[a][c];
  }
  if (hess) {
    const double ddpsi = lambda_ + mu_ / (J * J);
    const double alpha = A * (ddpsi - dpsi / J);
    const double beta = A * dpsi * s * s / J;  // A ψ'/(4A²J)
    const double half = 0.5 * dpsi;
    const double Amu = A * mu_;
    // μ A d_a·d_b (d_0 = −d_1 − d_2).
    const double d[3][2] = {{-(M[0] + M[1]), -(M[2] + M[3])}, {M[0], M[2]}, {M[1], M[3]}};
    double m[3][3];
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a <= b; ++a) m[a][b] = Amu * (d[a][0] * d[b][0] + d[a][1] * d[b][1]);
    double ag[3][3];
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) ag[a][c] = alpha * g[a][c];
    // H column-major 9 x 9: entry (row 3a + p, column 3b + q) at (3b + q) 9 + 3a + p.
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a <= b; ++a) {
        double B[3][3];
        const double diagonal = m[a][b] + beta * dot(S[a], S[b]);
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) B[p][q] = ag[a][p] * g[b][q] - beta * S[b][p] * S[a][q];
        for (int p = 0; p < 3; ++p) B[p][p] += diagonal;
        if (a == b) {
          for (int q = 0; q < 3; ++q)
            for (int p = 0; p < q; ++p) B[q][p] = B[p][q];  // exactly symmetric
        } else {
          // ∓ ψ'/2 [n̂]×: − for (0,1) and (1,2), + for (0,2) (the reverse of (2,0)).
          const double sign = (a == 0 && b == 2) ? half : -half;
          const double w0 = sign * nh[0], w1 = sign * nh[1], w2 = sign * nh[2];
          // + sign [n̂]×
          B[0][1] -= w2;
          B[1][0] += w2;
          B[0][2] += w1;
          B[2][0] -= w1;
          B[1][2] -= w0;
          B[2][1] += w0;
        }
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) {
            hess[(3 * b + q) * 9 + 3 * a + p] = B[p][q];
            hess[(3 * a + p) * 9 + 3 * b + q] = B[p][q];
          }
      }
  }
  return true;
}

}  // namespace sutura
