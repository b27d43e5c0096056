#pragma once
// Small MinimizationProblems with known minimisers, for the solver tests.
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/SparseCholesky>

#include "components/solvers/SparseDirectSolver.h"
#include "framework/mechanics/MinimizationProblem.h"

namespace sutura::test {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A sparse SPD (or, with shift < 0, indefinite) matrix: a 2-D grid Laplacian with springs
// of varied stiffness plus shift * I. Both triangles stored.
inline SparseMatrix gridMatrix(int nx, int ny, double shift, double stiffness = 100.0) {
  const int n = nx * ny;
  std::vector<Triplet> t;
  auto id = [&](int i, int j) { return j * nx + i; };
  auto spring = [&](int a, int b, double k) {
    t.emplace_back(a, a, k);
    t.emplace_back(b, b, k);
    t.emplace_back(a, b, -k);
    t.emplace_back(b, a, -k);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double k = stiffness * (1.0 + 0.5 * std::sin(0.7 * i + 1.3 * j));
      if (i + 1 < nx) spring(id(i, j), id(i + 1, j), k);
      if (j + 1 < ny) spring(id(i, j), id(i, j + 1), 0.7 * k);
    }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, shift);
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

inline Vector smoothVector(int n, double scale, double phase = 0.3) {
  Vector v(n);
  for (int i = 0; i < n; ++i) v[i] = scale * std::sin(0.37 * i + phase) + 0.5 * scale * std::cos(0.11 * i);
  return v;
}

// |A x - b| / |b| for a CHOLMOD factorisation and solve of the nx x ny grid matrix (shift 1)
// and a smooth right-hand side; +inf when the factorisation or the solve fails.
inline double cholmodGridResidual(int nx, int ny) {
  const SparseMatrix A = gridMatrix(nx, ny, 1.0);
  const Vector b = smoothVector(A.rows(), 1.0);
  SparseDirectSolver solver(LinearSolverKind::Cholmod);
  Vector x;
  if (!solver.factorize(A) || !solver.solve(b, x)) return kInf;
  return (A * x - b).norm() / b.norm();
}

// E = 1/2 X^T A X - b^T X (J, with A in N/m, b in N); minimiser A^-1 b.
class QuadraticProblem : public MinimizationProblem {
 public:
  QuadraticProblem(SparseMatrix A, Vector b) : A_(std::move(A)), b_(std::move(b)) {}
  int size() const override { return int(b_.size()); }
  double value(const Vector& X) override { return 0.5 * X.dot(A_ * X) - b_.dot(X); }
  bool gradient(const Vector& X, Vector& g) override {
    g = A_ * X - b_;
    return true;
  }
  bool hessian(const Vector&, SparseMatrix& H) override {
    ++hessianCalls;
    H = A_;
    return true;
  }
  double minJacobian(const Vector&) override { return kInf; }
  Vector exactMinimizer() const {
    Eigen::SimplicialLDLT<SparseMatrix> ldlt(A_);
    return ldlt.solve(b_);
  }
  int hessianCalls = 0;

 private:
  SparseMatrix A_;
  Vector b_;
};

// Strictly convex, not quadratic: E = 1/2 X^T A X - b^T X + c sum_i (sqrt(1 + (X_i/L)^2) - 1) L^2,
// with b chosen so that the given target X* is the minimiser (grad E(X*) = 0). The sum runs
// over `nonlinear` (every unknown when empty): a few unknowns with a small L are a local
// nonlinearity (stiffness c at 0, falling as (L/X)^3 beyond L) in a quadratic problem.
class ConvexProblem : public MinimizationProblem {
 public:
  ConvexProblem(SparseMatrix A, const Vector& target, double c, double L, std::vector<int> nonlinear = {})
      : A_(std::move(A)), c_(c), L_(L), nonlinear_(std::move(nonlinear)) {
    if (nonlinear_.empty())
      for (int i = 0; i < target.size(); ++i) nonlinear_.push_back(i);
    target_ = target;
    b_ = A_ * target;
    for (int i : nonlinear_) b_[i] += c_ * L_ * L_ * dphi(target[i]);
  }
  int size() const override { return int(b_.size()); }
  double value(const Vector& X) override {
    double e = 0.5 * X.dot(A_ * X) - b_.dot(X);
    for (int i : nonlinear_) e += c_ * L_ * L_ * (std::sqrt(1 + sq(X[i] / L_)) - 1);
    return e;
  }
  bool gradient(const Vector& X, Vector& g) override {
    g = A_ * X - b_;
    for (int i : nonlinear_) g[i] += c_ * L_ * L_ * dphi(X[i]);
    return true;
  }
  bool hessian(const Vector& X, SparseMatrix& H) override {
    H = A_;
    for (int i : nonlinear_) H.coeffRef(i, i) += c_ * L_ * L_ * d2phi(X[i]);
    return true;
  }
  double minJacobian(const Vector&) override { return kInf; }
  const Vector& exactMinimizer() const { return target_; }

 private:
  static double sq(double x) { return x * x; }
  double dphi(double x) const { return x / (L_ * L_ * std::sqrt(1 + sq(x / L_))); }
  double d2phi(double x) const { return 1.0 / (L_ * L_ * std::pow(1 + sq(x / L_), 1.5)); }
  SparseMatrix A_;
  Vector b_, target_;
  double c_, L_;
  std::vector<int> nonlinear_;
};

// A 1-D neo-Hookean bar of n elements of rest length h, node 0 fixed at 0, unknowns the
// positions of nodes 1..n, loaded by a force f (N) on the last node. Element stretch
// J = (x_{i+1} - x_i)/h; W(J) = mu/2 (J^2 - 1 - 2 ln J) + lambda/2 (J - 1)^2 per unit length
// (mu, lambda in N); infeasible (+inf) for J <= 0. Every element carries the force f, so
// the exact stretch solves W'(J) = mu (J - 1/J) + lambda (J - 1) = f.
class BarrierBarProblem : public MinimizationProblem, public LoadScaling {
 public:
  // Load stepping hook: the end force is scale x f.
  void setLoadScale(double s) override {
    scale = s;
    ++scaleCalls;
  }
  double scale = 1.0;
  int scaleCalls = 0;
  BarrierBarProblem(int n, double h, double mu, double lambda, double f)
      : n_(n), h_(h), mu_(mu), lambda_(lambda), f_(f) {}
  int size() const override { return n_; }
  Vector restPositions() const {
    Vector X(n_);
    for (int i = 0; i < n_; ++i) X[i] = (i + 1) * h_;
    return X;
  }
  double value(const Vector& X) override {
    double e = -scale * f_ * X[n_ - 1];
    for (int k = 0; k < n_; ++k) {
      const double J = stretchOf(X, k);
      if (!(J > 0)) return kInf;
      e += h_ * (0.5 * mu_ * (J * J - 1 - 2 * std::log(J)) + 0.5 * lambda_ * (J - 1) * (J - 1));
    }
    return e;
  }
  bool gradient(const Vector& X, Vector& g) override {
    g = Vector::Zero(n_);
    g[n_ - 1] = -scale * f_;
    for (int k = 0; k < n_; ++k) {
      const double J = stretchOf(X, k);
      if (!(J > 0)) return false;
      const double s = mu_ * (J - 1 / J) + lambda_ * (J - 1);  // dW/dJ; dJ/dx = +-1/h, times h
      g[k] += s;
      if (k > 0) g[k - 1] -= s;
    }
    return true;
  }
  bool hessian(const Vector& X, SparseMatrix& H) override {
    std::vector<Triplet> t;
    for (int k = 0; k < n_; ++k) {
      const double J = stretchOf(X, k);
      if (!(J > 0)) return false;
      const double kk = (mu_ * (1 + 1 / (J * J)) + lambda_) / h_;
      t.emplace_back(k, k, kk);
      if (k > 0) {
        t.emplace_back(k - 1, k - 1, kk);
        t.emplace_back(k, k - 1, -kk);
        t.emplace_back(k - 1, k, -kk);
      }
    }
    H.resize(n_, n_);
    H.setFromTriplets(t.begin(), t.end());
    H.makeCompressed();
    return true;
  }
  double minJacobian(const Vector& X) override {
    double m = kInf;
    for (int k = 0; k < n_; ++k) m = std::min(m, stretchOf(X, k));
    return m;
  }
  // Exact stretch: positive root of (mu + lambda) J^2 - (lambda + f) J - mu = 0.
  double exactStretch() const {
    const double a = mu_ + lambda_, b = -(lambda_ + f_), c = -mu_;
    return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
  }
  Vector exactMinimizer() const {
    Vector X(n_);
    for (int i = 0; i < n_; ++i) X[i] = (i + 1) * h_ * exactStretch();
    return X;
  }

 private:
  double stretchOf(const Vector& X, int k) const { return (X[k] - (k == 0 ? 0.0 : X[k - 1])) / h_; }
  int n_;
  double h_, mu_, lambda_, f_;
};

// Separable log barrier next to an infeasible region: E = sum_i k/2 (X_i - a_i)^2 - m ln X_i
// (k in N/m, m in J, a_i < 0 in m), +inf for X_i <= 0. The quadratic alone would put every
// X_i at a_i < 0; the minimiser X_i = (a_i + sqrt(a_i^2 + 4 m / k)) / 2 sits close to the
// barrier, where the curvature k + m / X_i^2 is ~100x that at the start: full Newton steps
// from the start land in the infeasible region.
class LogBarrierProblem : public MinimizationProblem {
 public:
  LogBarrierProblem(int n, double k, double m) : k_(k), m_(m), a_(n) {
    for (int i = 0; i < n; ++i) a_[i] = -0.01 * (1.0 + 0.5 * std::sin(1.7 * i));
  }
  int size() const override { return int(a_.size()); }
  Vector start() const { return Vector::Constant(size(), 0.05); }
  double value(const Vector& X) override {
    double e = 0;
    for (int i = 0; i < size(); ++i) {
      if (!(X[i] > 0)) return kInf;
      e += 0.5 * k_ * (X[i] - a_[i]) * (X[i] - a_[i]) - m_ * std::log(X[i]);
    }
    return e;
  }
  bool gradient(const Vector& X, Vector& g) override {
    g.resize(size());
    for (int i = 0; i < size(); ++i) {
      if (!(X[i] > 0)) return false;
      g[i] = k_ * (X[i] - a_[i]) - m_ / X[i];
    }
    return true;
  }
  bool hessian(const Vector& X, SparseMatrix& H) override {
    H.resize(size(), size());
    std::vector<Triplet> t;
    for (int i = 0; i < size(); ++i) {
      if (!(X[i] > 0)) return false;
      t.emplace_back(i, i, k_ + m_ / (X[i] * X[i]));
    }
    H.setFromTriplets(t.begin(), t.end());
    H.makeCompressed();
    return true;
  }
  double minJacobian(const Vector& X) override { return X.minCoeff(); }
  Vector exactMinimizer() const {
    Vector x(size());
    for (int i = 0; i < size(); ++i) x[i] = 0.5 * (a_[i] + std::sqrt(a_[i] * a_[i] + 4 * m_ / k_));
    return x;
  }

 private:
  double k_, m_;
  Vector a_;
};

// The extended Rosenbrock valley (a non-convex, badly scaled well), scaled to J:
// E = s sum_{i<n-1} [100 (X_{i+1} - X_i^2)^2 + (1 - X_i)^2]; unique minimiser X = 1, E = 0
// (for n <= 3; n = 4..7 has one more local minimiser near X_0 = -1). Hessian indefinite
// away from the valley.
class RosenbrockProblem : public MinimizationProblem {
 public:
  explicit RosenbrockProblem(int n, double scale = 1.0) : n_(n), s_(scale) {}
  int size() const override { return n_; }
  Vector start() const {
    Vector x(n_);
    for (int i = 0; i < n_; ++i) x[i] = i % 2 ? 1.0 : -1.2;
    return x;
  }
  double value(const Vector& X) override {
    double e = 0;
    for (int i = 0; i + 1 < n_; ++i) e += 100 * sq(X[i + 1] - X[i] * X[i]) + sq(1 - X[i]);
    return s_ * e;
  }
  bool gradient(const Vector& X, Vector& g) override {
    g = Vector::Zero(n_);
    for (int i = 0; i + 1 < n_; ++i) {
      const double r = X[i + 1] - X[i] * X[i];
      g[i] += s_ * (-400 * X[i] * r - 2 * (1 - X[i]));
      g[i + 1] += s_ * 200 * r;
    }
    return true;
  }
  bool hessian(const Vector& X, SparseMatrix& H) override {
    std::vector<Triplet> t;
    for (int i = 0; i + 1 < n_; ++i) {
      const double r = X[i + 1] - X[i] * X[i];
      t.emplace_back(i, i, s_ * (-400 * r + 800 * X[i] * X[i] + 2));
      t.emplace_back(i, i + 1, -400 * s_ * X[i]);
      t.emplace_back(i + 1, i, -400 * s_ * X[i]);
      t.emplace_back(i + 1, i + 1, 200 * s_);
    }
    H.resize(n_, n_);
    H.setFromTriplets(t.begin(), t.end());
    H.makeCompressed();
    return true;
  }
  double minJacobian(const Vector&) override { return kInf; }
  Vector exactMinimizer() const { return Vector::Ones(n_); }

 private:
  static double sq(double x) { return x * x; }
  int n_;
  double s_;
};

// E = sum_i (X_i^2 - 1)^2 / 4 (J, X in m): concave for |X_i| < 1/sqrt(3), minima at +-1.
class DoubleWell : public MinimizationProblem {
 public:
  int size() const override { return 5; }
  double value(const Vector& X) override { return 0.25 * (X.array().square() - 1).square().sum(); }
  bool gradient(const Vector& X, Vector& g) override {
    g = X.array().cube() - X.array();
    return true;
  }
  bool hessian(const Vector& X, SparseMatrix& H) override {
    H.resize(5, 5);
    std::vector<Triplet> t;
    for (int i = 0; i < 5; ++i) t.emplace_back(i, i, 3 * X[i] * X[i] - 1);
    H.setFromTriplets(t.begin(), t.end());
    H.makeCompressed();
    return true;
  }
  double minJacobian(const Vector&) override { return kInf; }
};

// Counts Hessian evaluations of any problem (full Newton must refresh it every iteration).
class CountingProblem : public MinimizationProblem {
 public:
  explicit CountingProblem(MinimizationProblem& p) : p_(p) {}
  int size() const override { return p_.size(); }
  double value(const Vector& X) override {
    ++values;
    return p_.value(X);
  }
  bool gradient(const Vector& X, Vector& g) override {
    ++gradients;
    return p_.gradient(X, g);
  }
  bool hessian(const Vector& X, SparseMatrix& H) override {
    ++hessians;
    return p_.hessian(X, H);
  }
  double minJacobian(const Vector& X) override { return p_.minJacobian(X); }
  long values = 0, gradients = 0, hessians = 0;

 private:
  MinimizationProblem& p_;
};

}  // namespace sutura::test
