#pragma once
// Second-order forward-mode differentiation of a function of N variables: a HessianJet
// carries a value, its gradient and its Hessian, and +, -, * and the functions below
// propagate all three by the chain rule. Derivatives are exact to round-off (no step),
// for kernels whose closed-form Hessian would be long and error-prone to write by hand
// (SkinBending's dihedral angle). Cost: O(N²) per operation, so for small N only.
#include <array>
#include <cmath>

namespace sutura {

template <int N>
struct HessianJet {
  double value = 0;
  std::array<double, N> gradient{};
  std::array<double, N * N> hessian{};  // row-major, symmetric

  // The variable number `index` at `v`.
  static HessianJet variable(double v, int index) {
    HessianJet j;
    j.value = v;
    j.gradient[index] = 1;
    return j;
  }
  double h(int i, int k) const { return hessian[i * N + k]; }
};

template <int N>
HessianJet<N> operator+(const HessianJet<N>& a, const HessianJet<N>& b) {
  HessianJet<N> r;
  r.value = a.value + b.value;
  for (int i = 0; i < N; ++i) r.gradient[i] = a.gradient[i] + b.gradient[i];
  for (int i = 0; i < N * N; ++i) r.hessian[i] = a.hessian[i] + b.hessian[i];
  return r;
}

template <int N>
HessianJet<N> operator-(const HessianJet<N>& a, const HessianJet<N>& b) {
  HessianJet<N> r;
  r.value = a.value - b.value;
  for (int i = 0; i < N; ++i) r.gradient[i] = a.gradient[i] - b.gradient[i];
  for (int i = 0; i < N * N; ++i) r.hessian[i] = a.hessian[i] - b.hessian[i];
  return r;
}

// (ab)'' = a b'' + b a'' + a' b'ᵀ + b' a'ᵀ.
template <int N>
HessianJet<N> operator*(const HessianJet<N>& a, const HessianJet<N>& b) {
  HessianJet<N> r;
  r.value = a.value * b.value;
  for (int i = 0; i < N; ++i) r.gradient[i] = a.value * b.gradient[i] + b.value * a.gradient[i];
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < N; ++k)
      r.hessian[i * N + k] = a.value * b.h(i, k) + b.value * a.h(i, k) + a.gradient[i] * b.gradient[k] +
                             b.gradient[i] * a.gradient[k];
  return r;
}

// f(u), given f, f' and f'' at u's value: f(u)'' = f' u'' + f'' u' u'ᵀ.
template <int N>
HessianJet<N> compose(const HessianJet<N>& u, double f, double d1, double d2) {
  HessianJet<N> r;
  r.value = f;
  for (int i = 0; i < N; ++i) r.gradient[i] = d1 * u.gradient[i];
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < N; ++k) r.hessian[i * N + k] = d1 * u.h(i, k) + d2 * u.gradient[i] * u.gradient[k];
  return r;
}

// Precondition: u > 0.
template <int N>
HessianJet<N> jetSqrt(const HessianJet<N>& u) {
  const double s = std::sqrt(u.value);
  return compose(u, s, 0.5 / s, -0.25 / (s * u.value));
}

// atan2(y, x) with its partial derivatives (r² = x² + y²): ∂y = x/r², ∂x = −y/r²,
// ∂yy = −2xy/r⁴ = −∂xx, ∂xy = (y² − x²)/r⁴. Precondition: r² > 0.
template <int N>
HessianJet<N> jetAtan2(const HessianJet<N>& y, const HessianJet<N>& x) {
  const double r2 = x.value * x.value + y.value * y.value, r4 = r2 * r2;
  const double dy = x.value / r2, dx = -y.value / r2;
  const double dyy = -2 * x.value * y.value / r4, dxy = (y.value * y.value - x.value * x.value) / r4;
  HessianJet<N> r;
  r.value = std::atan2(y.value, x.value);
  for (int i = 0; i < N; ++i) r.gradient[i] = dy * y.gradient[i] + dx * x.gradient[i];
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < N; ++k)
      r.hessian[i * N + k] = dy * y.h(i, k) + dx * x.h(i, k) +
                             dyy * (y.gradient[i] * y.gradient[k] - x.gradient[i] * x.gradient[k]) +
                             dxy * (y.gradient[i] * x.gradient[k] + x.gradient[i] * y.gradient[k]);
  return r;
}

}  // namespace sutura
