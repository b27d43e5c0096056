#include "components/forcefields/NeoHookean.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include <Eigen/Dense>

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

// One element per lane of a SIMD register (a GCC/Clang vector type: arithmetic is lane by
// lane, a double operand is broadcast). The kernel below is one template, instantiated for
// double (evaluateElement) and for Lanes (evaluateLanes), so each lane performs the scalar
// kernel's operations in the same order (the build contracts no a*b+c into an FMA) and its
// results have the same bits.
constexpr int kLanes = EnergyTerm::kLanes;
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));

// Reads and writes of entry i of a kernel array: plain for double, the interleaved lanes of
// EnergyTerm::evaluateLanes for Lanes (memcpy: unaligned, no aliasing question).
inline void load(const double* in, int i, double& v) { v = in[i]; }
inline void load(const double* in, int i, Lanes& v) { std::memcpy(&v, in + i * kLanes, sizeof v); }
inline void store(double* out, int i, const double& v) { out[i] = v; }
inline void store(double* out, int i, const Lanes& v) { std::memcpy(out + i * kLanes, &v, sizeof v); }

// `!(J > 0)` also catches NaN from non-finite input.
inline bool feasible(const double& J) { return J > 0 && std::isfinite(J); }
inline bool feasible(const Lanes& J, int count) {
  for (int l = 0; l < count; ++l)
    if (!feasible(J[l])) return false;
  return true;
}
inline void logarithm(const double& J, double& out) { out = std::log(J); }
inline void logarithm(const Lanes& J, Lanes& out) {
  for (int l = 0; l < kLanes; ++l) out[l] = std::log(J[l]);
}

template <class T>
inline void cross(const T* u, const T* v, T* w) {
  w[0] = u[1] * v[2] - u[2] * v[1];
  w[1] = u[2] * v[0] - u[0] * v[2];
  w[2] = u[0] * v[1] - u[1] * v[0];
}
template <class T>
inline void dot(const T* u, const T* v, T& out) {
  out = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}

// What the kernel reads of an element's rest shape (NeoHookeanTerm::RestElement).
template <class T>
struct RestShape {
  T M[9];  // Dm⁻¹, column-major
  T V, s;  // rest volume and 1/(6V)
};

// The deformed edges e_i = x_i − x_0 of a tetrahedron (xe node-major, 4 x 3),
// F = [e1 e2 e3] Dm⁻¹ (F_ij = Σ_k e_k+1,i M_kj, M = Dm⁻¹ column-major) and J = det F
// = F_0·(F_1 × F_2) on the columns of F: J from F itself, not from the edges, so that at
// rest the first-order round-off of F cancels in |F|² − 3 − 2 ln J (the energy of a
// stress-free element is zero to second order).
template <class T>
struct Deformation {
  T e[3][3];  // e[i - 1][c]: coordinate c of edge i
  T F[3][3];  // F[j][i] = F_ij (column j)
  T J;
  [[gnu::always_inline]] Deformation(const T* xe, const T* M) {
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < 3; ++c) e[i][c] = xe[3 * (i + 1) + c] - xe[c];
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        F[j][i] = e[0][i] * M[3 * j] + e[1][i] * M[3 * j + 1] + e[2][i] * M[3 * j + 2];
    T c[3];
    cross(F[1], F[2], c);
    dot(F[0], c, J);
  }
};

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
// Called once J is known to be feasible; `grad` and `hess` as in evaluateElement, through
// store(). Always inlined, so that each clone of neoHookeanLanes below compiles it for its own
// instruction set.
template <class T>
[[gnu::always_inline]] inline void energyAndDerivatives(const Deformation<T>& d, const RestShape<T>& r,
                                                        double mu, double lambda, T& value, double* grad,
                                                        double* hess) {
  const T(&E)[3][3] = d.e;
  const T(&F)[3][3] = d.F;
  const T& J = d.J;
  // P_a = F d_a with d_a = row a − 1 of M = Dm⁻¹.
  const T* M = r.M;
  T P[4][3];
  for (int a = 1; a < 4; ++a)
    for (int i = 0; i < 3; ++i) P[a][i] = F[0][i] * M[a - 1] + F[1][i] * M[a + 2] + F[2][i] * M[a + 5];
  T F0, F1, F2;
  dot(F[0], F[0], F0);
  dot(F[1], F[1], F1);
  dot(F[2], F[2], F2);
  const T I1 = F0 + F1 + F2;
  const T& V = r.V;
  T logJ;
  logarithm(J, logJ);
  value = V * (0.5 * mu * (I1 - 3.0 - 2.0 * logJ) + 0.5 * lambda * (J - 1.0) * (J - 1.0));
  if (!grad && !hess) return;

  // G_a = ∂J/∂x_a from the edges.
  T G[4][3];
  cross(E[1], E[2], G[1]);
  cross(E[2], E[0], G[2]);
  cross(E[0], E[1], G[3]);
  const T& s = r.s;
  for (int a = 1; a < 4; ++a)
    for (int c = 0; c < 3; ++c) G[a][c] *= s;
  for (int c = 0; c < 3; ++c) {
    G[0][c] = -(G[1][c] + G[2][c] + G[3][c]);
    P[0][c] = -(P[1][c] + P[2][c] + P[3][c]);
  }
  const T dpsi = lambda * (J - 1.0) - mu / J;
  if (grad) {
    const T Vmu = V * mu, Vdpsi = V * dpsi;
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 3; ++c) store(grad, 3 * a + c, Vmu * P[a][c] + Vdpsi * G[a][c]);
  }
  if (hess) {
    const T ddpsi = lambda + mu / (J * J);
    const T Vmu = V * mu, Vddpsi = V * ddpsi, t = dpsi / 6.0;
    // μ V d_a·d_b, upper triangle in node pairs (d_a = row a − 1 of M, d_0 = −Σ d_a).
    T dd[4][3];
    for (int j = 0; j < 3; ++j) {
      dd[1][j] = M[3 * j];
      dd[2][j] = M[3 * j + 1];
      dd[3][j] = M[3 * j + 2];
      dd[0][j] = -(dd[1][j] + dd[2][j] + dd[3][j]);
    }
    T m[4][4];
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a <= b; ++a) {
        T ab;
        dot(dd[a], dd[b], ab);
        m[a][b] = Vmu * ab;
      }
    // V ψ' F (d_a × d_b) = ψ'/6 (an edge combination, see above), a < b.
    T w[4][4][3];
    for (int c = 0; c < 3; ++c) {
      w[1][2][c] = t * E[2][c];
      w[1][3][c] = -t * E[1][c];
      w[2][3][c] = t * E[0][c];
      w[0][1][c] = t * (E[2][c] - E[1][c]);
      w[0][2][c] = t * (E[0][c] - E[2][c]);
      w[0][3][c] = t * (E[1][c] - E[0][c]);
    }
    T sG[4][3];
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 3; ++c) sG[a][c] = Vddpsi * G[a][c];
    // H column-major 12 x 12: entry (row 3a + p, column 3b + q) at (3b + q) 12 + 3a + p.
    for (int b = 0; b < 4; ++b) {
      for (int a = 0; a < b; ++a) {
        T B[3][3];  // B[p][q]
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) B[p][q] = sG[a][p] * G[b][q];
        const T* wv = w[a][b];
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
            store(hess, (3 * b + q) * 12 + 3 * a + p, B[p][q]);
            store(hess, (3 * a + p) * 12 + 3 * b + q, B[p][q]);
          }
      }
      // The diagonal block, exactly symmetric.
      for (int q = 0; q < 3; ++q)
        for (int p = 0; p <= q; ++p) {
          const T v = sG[b][p] * G[b][q] + (p == q ? m[b][b] : T{});
          store(hess, (3 * b + q) * 12 + 3 * b + p, v);
          store(hess, (3 * b + p) * 12 + 3 * b + q, v);
        }
    }
  }
}

// evaluateLanes' work, compiled for AVX2 (4 doubles a register) and for the baseline x86-64
// (two SSE2 halves), the loader picking one at run time; other architectures build the
// generic version only.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SUTURA_LANE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SUTURA_LANE_CLONES
#endif

SUTURA_LANE_CLONES
bool neoHookeanLanes(const double* const* dmInv, const double* volume, const double* inverseSixVolume,
                     int count, double mu, double lambda, const double* xe, double* value, double* grad,
                     double* hess) {
  Lanes x[12];
  for (int i = 0; i < 12; ++i) load(xe, i, x[i]);
  RestShape<Lanes> r;
  for (int l = 0; l < kLanes; ++l) {
    for (int i = 0; i < 9; ++i) r.M[i][l] = dmInv[l][i];
    r.V[l] = volume[l];
    r.s[l] = inverseSixVolume[l];
  }
  const Deformation<Lanes> d(x, r.M);
  if (!feasible(d.J, count)) return false;
  Lanes v;
  energyAndDerivatives(d, r, mu, lambda, v, grad, hess);
  store(value, 0, v);
  return true;
}

}  // namespace

double NeoHookeanTerm::elementJacobian(int e, const double* xe) const {
  const Deformation<double> d(xe, rest_[e].dmInv);
  return std::isfinite(d.J) ? d.J : -std::numeric_limits<double>::infinity();
}

// The projected element Hessian. H_e = V Dᵀ K D with K = ∂²W/∂F² (9 x 9) and D = ∂vec F/∂x_e
// (9 x 12, of full rank 9: δF = Σ_a δx_a d_aᵀ), so H_e is positive semi-definite exactly when K
// is, and V Dᵀ K₊ D, K₊ the clamped K, is PSD and equals H_e wherever H_e is PSD (the stress-
// derivative projection of Teran, Sifakis, Irving and Fedkiw, SCA 2005). K = μ I + ψ'' g gᵀ +
// ψ' ∂²J/∂F² has a closed-form eigensystem on the SVD F = U Σ Vᵀ (Smith, de Goes and Kim,
// "Analytic eigensystems for isotropic distortion energies", ACM TOG 38, 2019), modes
// orthonormal in the Frobenius product:
//   twist k: (u_j v_iᵀ − u_i v_jᵀ)/√2, eigenvalue μ + ψ' σ_k;  flip k: (u_j v_iᵀ + u_i v_jᵀ)/√2,
//   μ − ψ' σ_k  ({i, j, k} = {0, 1, 2}; g and the scaling modes are diagonal in U, V, so these
//   see only μ I and ψ' ∂²J/∂F², whose eigenvalue is the second derivative of det(Σ + t A) / 2);
//   scaling: U diag(q) Vᵀ for the eigenpairs (a, q) of the 3 x 3 matrix
//   μ I + ψ'' ĝ ĝᵀ + ψ' S, ĝ = (σ_1σ_2, σ_0σ_2, σ_0σ_1), S_ij = σ_k (i ≠ j), S_ii = 0.
// H_e already holds V Dᵀ K D, so each negative mode M is taken out of it: H₊ = H_e − V a w wᵀ
// with w_a = M d_a (d_a the shape-function gradients), exactly symmetric.
bool NeoHookeanTerm::projectElementHessian(int e, const double* xe, double* hess) const {
  const RestElement& rest = rest_[e];
  const Deformation<double> d(xe, rest.dmInv);
  if (!(d.J > 0)) return false;
  Eigen::Matrix3d F;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) F(i, j) = d.F[j][i];
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  Eigen::Vector3d s = svd.singularValues();
  if (U.determinant() < 0) {  // rotations U and V, so that Σ carries the sign of det F (> 0)
    U.col(2) *= -1;
    s[2] *= -1;
  }
  if (V.determinant() < 0) {
    V.col(2) *= -1;
    s[2] *= -1;
  }
  const double J = d.J;
  const double dpsi = lambda_ * (J - 1.0) - mu_ / J, ddpsi = lambda_ + mu_ / (J * J);

  struct Mode {
    double eigenvalue;
    Eigen::Matrix3d M;
  };
  Mode modes[9];
  int count = 0;
  double largest = 0;
  constexpr double kInvSqrt2 = 0.70710678118654752440;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const Eigen::Matrix3d a = U.col(j) * V.col(i).transpose(), b = U.col(i) * V.col(j).transpose();
    modes[count++] = {mu_ + dpsi * s[k], kInvSqrt2 * (a - b)};
    modes[count++] = {mu_ - dpsi * s[k], kInvSqrt2 * (a + b)};
  }
  const Eigen::Vector3d gHat(s[1] * s[2], s[0] * s[2], s[0] * s[1]);
  Eigen::Matrix3d A = mu_ * Eigen::Matrix3d::Identity() + ddpsi * gHat * gHat.transpose();
  A(0, 1) += dpsi * s[2];
  A(1, 0) += dpsi * s[2];
  A(0, 2) += dpsi * s[1];
  A(2, 0) += dpsi * s[1];
  A(1, 2) += dpsi * s[0];
  A(2, 1) += dpsi * s[0];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> scaling(A);
  for (int m = 0; m < 3; ++m)
    modes[count++] = {scaling.eigenvalues()[m],
                      U * scaling.eigenvectors().col(m).asDiagonal() * V.transpose()};
  for (const Mode& mode : modes) largest = std::max(largest, std::abs(mode.eigenvalue));
  // Below this a negative eigenvalue is round-off (as in ElementProjection.cpp).
  const double roundOff = 1e-12 * largest;

  // Shape-function gradients d_a (rows of Dm⁻¹, d_0 = −Σ d_a).
  Eigen::Vector3d grads[4];
  for (int a = 1; a < 4; ++a)
    for (int j = 0; j < 3; ++j) grads[a][j] = rest.dmInv[3 * j + a - 1];
  grads[0] = -(grads[1] + grads[2] + grads[3]);
  bool changed = false;
  for (const Mode& mode : modes) {
    if (!(mode.eigenvalue < -roundOff)) continue;
    double w[12];
    for (int a = 0; a < 4; ++a) {
      const Eigen::Vector3d wa = mode.M * grads[a];
      for (int c = 0; c < 3; ++c) w[3 * a + c] = wa[c];
    }
    const double scale = rest.volume * mode.eigenvalue;
    for (int col = 0; col < 12; ++col)
      for (int row = 0; row < 12; ++row)
        hess[row + 12 * col] -= scale * (w[row] * w[col]);  // the product first: exactly symmetric
    changed = true;
  }
  return changed;
}

bool NeoHookeanTerm::evaluateElement(int e, const double* xe, double& value, double* grad,
                                     double* hess) const {
  const RestElement& rest = rest_[e];
  RestShape<double> r;
  std::copy(rest.dmInv, rest.dmInv + 9, r.M);
  r.V = rest.volume;
  r.s = rest.inverseSixVolume;
  const Deformation<double> d(xe, r.M);
  if (!feasible(d.J)) return false;
  energyAndDerivatives(d, r, mu_, lambda_, value, grad, hess);
  return true;
}

bool NeoHookeanTerm::evaluateLanes(int first, int count, const double* xe, double* value, double* grad,
                                   double* hess) const {
  // Padding lanes repeat the last element's rest shape (and so stay finite).
  const double* dmInv[kLanes];
  double volume[kLanes], inverseSixVolume[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    const RestElement& r = rest_[first + std::min(l, count - 1)];
    dmInv[l] = r.dmInv;
    volume[l] = r.volume;
    inverseSixVolume[l] = r.inverseSixVolume;
  }
  return neoHookeanLanes(dmInv, volume, inverseSixVolume, count, mu_, lambda_, xe, value, grad, hess);
}

}  // namespace sutura
