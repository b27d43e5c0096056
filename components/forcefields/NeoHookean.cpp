#include "components/forcefields/NeoHookean.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Dense>

#include "components/forcefields/RawVec3.h"

namespace sutura {

namespace {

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
  rest_.resize(count);
  for (int e = 0; e < count; ++e) {
    const int t = meshTet_[e];
    assert(t >= 0 && t < rest.tetCount());
    const auto& tet = rest.tets[t];
    nodes_[e] = tet;
    Mat3 dm;
    for (int k = 0; k < 3; ++k) dm.col(k) = rest.points.col(tet[k + 1]) - rest.points.col(tet[0]);
    const double det = dm.determinant();
    assert(det > 0 && std::isfinite(det));
    RestElement& r = rest_[e];
    Eigen::Map<Mat3>(r.dmInv) = dm.inverse();
    r.volume = det / 6.0;
    r.inverseSixVolume = 1.0 / det;
  }
}

double NeoHookeanTerm::density(double mu, double lambda, const double* F3x3ColumnMajor) {
  const Eigen::Map<const Mat3> F(F3x3ColumnMajor);
  const double J = F.determinant();
  if (!(J > 0) || !std::isfinite(J)) return std::numeric_limits<double>::infinity();
  return 0.5 * mu * (F.squaredNorm() - 3.0 - 2.0 * std::log(J)) + 0.5 * lambda * (J - 1.0) * (J - 1.0);
}

namespace {

// The deformed edges e_i = x_i − x_0 of a tetrahedron (xe node-major, 4 x 3) and
// F = [e1 e2 e3] Dm⁻¹ (F_ij = Σ_k e_k+1,i M_kj, M = Dm⁻¹ column-major).
struct Deformation {
  double e[3][3];  // e[i - 1][c]: coordinate c of edge i
  double F[3][3];  // F[j][i] = F_ij (column j)
  Deformation(const double* xe, const double* M) {
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < 3; ++c) e[i][c] = xe[3 * (i + 1) + c] - xe[c];
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        F[j][i] = e[0][i] * M[3 * j] + e[1][i] * M[3 * j + 1] + e[2][i] * M[3 * j + 2];
  }
};

using raw::cross;
using raw::dot;

}  // namespace

// det F = F_0·(F_1 × F_2) on the columns of F.
static inline double determinant(const double (&F)[3][3]) {
  double c[3];
  cross(F[1], F[2], c);
  return dot(F[0], c);
}

double NeoHookeanTerm::elementJacobian(int e, const double* xe) const {
  const Deformation d(xe, rest_[e].dmInv);
  const double J = determinant(d.F);
  return std::isfinite(J) ? J : -std::numeric_limits<double>::infinity();
}

// The kernel in closed form on the deformed edges (no general matrix product but F itself):
//   J = det F = e1·(e2 × e3)/(6V),  ∂J/∂x_a = G_a:  G_1 = (e2 × e3)/(6V), G_2 = (e3 × e1)/(6V),
//   G_3 = (e1 × e2)/(6V), G_0 = −(G_1 + G_2 + G_3);
//   F = [e1 e2 e3] Dm⁻¹, P_a = F d_a (a = 1..3), P_0 = −Σ P_a.
// With ψ(J) = −μ ln J + λ/2 (J − 1)², the gradient is ∂E/∂x_a = V (μ P_a + ψ' G_a) and the
// 3x3 block (a, b) of the Hessian, from ∂²W/∂F² = μ I + ψ'' vec(g) vec(g)ᵀ + ψ' ∂²J/∂F²
// (g = ∂J/∂F, ∂²J/∂F_ij∂F_kl = ε_ikm ε_jln F_mn), is
//   H_ab = V [ μ (d_a·d_b) I + ψ'' G_a G_bᵀ − ψ' [F (d_a × d_b)]× ],
// where the rows d_1..d_3 of Dm⁻¹ (d_0 = −Σ d_a) give
// d_2 × d_3 = (X_1 − X_0)/(6V) and cyclically, so that V F (d_a × d_b) is an edge over 6:
//   (1,2): e3,  (1,3): −e2,  (2,3): e1,  (0,1): e3 − e2,  (0,2): e1 − e3,  (0,3): e2 − e1.
// The last block is antisymmetric and changes sign with (a, b), so H is symmetric: only the
// blocks a <= b are computed, the others are their transposes.
bool NeoHookeanTerm::evaluateElement(int e, const double* xe, double& value, double* grad,
                                     double* hess) const {
  const RestElement& r = rest_[e];
  const Deformation d(xe, r.dmInv);
  const double(&E)[3][3] = d.e;
  const double(&F)[3][3] = d.F;
  // J = det F from F itself, not from the edges: at rest, the first-order round-off of F
  // then cancels in |F|² − 3 − 2 ln J (the energy of a stress-free element is zero to
  // second order).
  const double J = determinant(F);
  // `!(J > 0)` also catches NaN from non-finite input.
  if (!(J > 0) || !std::isfinite(J)) return false;
  // P_a = F d_a with d_a = row a − 1 of M = Dm⁻¹.
  const double* M = r.dmInv;
  double P[4][3];
  for (int a = 1; a < 4; ++a)
    for (int i = 0; i < 3; ++i) P[a][i] = F[0][i] * M[a - 1] + F[1][i] * M[a + 2] + F[2][i] * M[a + 5];
  const double I1 = dot(F[0], F[0]) + dot(F[1], F[1]) + dot(F[2], F[2]);
  const double V = r.volume;
  const double logJ = std::log(J);
  value = V * (0.5 * mu_ * (I1 - 3.0 - 2.0 * logJ) + 0.5 * lambda_ * (J - 1.0) * (J - 1.0));
  if (!grad && !hess) return true;

  // G_a = ∂J/∂x_a from the edges.
  double G[4][3];
  cross(E[1], E[2], G[1]);
  cross(E[2], E[0], G[2]);
  cross(E[0], E[1], G[3]);
  const double s = r.inverseSixVolume;
  for (int a = 1; a < 4; ++a)
    for (int c = 0; c < 3; ++c) G[a][c] *= s;
  for (int c = 0; c < 3; ++c) {
    G[0][c] = -(G[1][c] + G[2][c] + G[3][c]);
    P[0][c] = -(P[1][c] + P[2][c] + P[3][c]);
  }
  const double dpsi = lambda_ * (J - 1.0) - mu_ / J;
  if (grad) {
    const double Vmu = V * mu_, Vdpsi = V * dpsi;
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 3; ++c) grad[3 * a + c] = Vmu * P[a][c] + Vdpsi * G[a][c];
  }
  if (hess) {
    const double ddpsi = lambda_ + mu_ / (J * J);
    const double Vmu = V * mu_, Vddpsi = V * ddpsi, t = dpsi / 6.0;
    // μ V d_a·d_b, upper triangle in node pairs (d_a = row a − 1 of M, d_0 = −Σ d_a).
    double d[4][3];
    for (int j = 0; j < 3; ++j) {
      d[1][j] = M[3 * j];
      d[2][j] = M[3 * j + 1];
      d[3][j] = M[3 * j + 2];
      d[0][j] = -(d[1][j] + d[2][j] + d[3][j]);
    }
    double m[4][4];
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a <= b; ++a) m[a][b] = Vmu * dot(d[a], d[b]);
    // V ψ' F (d_a × d_b) = ψ'/6 (an edge combination, see above), a < b.
    double w[4][4][3];
    for (int c = 0; c < 3; ++c) {
      w[1][2][c] = t * E[2][c];
      w[1][3][c] = -t * E[1][c];
      w[2][3][c] = t * E[0][c];
      w[0][1][c] = t * (E[2][c] - E[1][c]);
      w[0][2][c] = t * (E[0][c] - E[2][c]);
      w[0][3][c] = t * (E[1][c] - E[0][c]);
    }
    double sG[4][3];
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 3; ++c) sG[a][c] = Vddpsi * G[a][c];
    // H column-major 12 x 12: entry (row 3a + p, column 3b + q) at (3b + q) 12 + 3a + p.
    for (int b = 0; b < 4; ++b) {
      for (int a = 0; a < b; ++a) {
        double B[3][3];  // B[p][q]
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) B[p][q] = sG[a][p] * G[b][q];
        const double* wv = w[a][b];
        for (int p = 0; p < 3; ++p) B[p][p] += m[a][b];
        // − [w]×
        B[0][1] += wv[2];
        B[1][0] -= wv[2];
        B[0][2] -= wv[1];
        B[2][0] += wv[1];
        B[1][2] += wv[0];
        B[2][1] -= wv[0];
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) {
            hess[(3 * b + q) * 12 + 3 * a + p] = B[p][q];
            hess[(3 * a + p) * 12 + 3 * b + q] = B[p][q];
          }
      }
      // The diagonal block, exactly symmetric.
      for (int q = 0; q < 3; ++q)
        for (int p = 0; p <= q; ++p) {
          const double v = sG[b][p] * G[b][q] + (p == q ? m[b][b] : 0.0);
          hess[(3 * b + q) * 12 + 3 * b + p] = v;
          hess[(3 * b + p) * 12 + 3 * b + q] = v;
        }
    }
  }
  return true;
}

}  // namespace sutura
