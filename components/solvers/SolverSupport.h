#pragma once
// Small pieces every minimiser shares: stopping criteria in physical units, norms,
// a stopwatch and an instrumented view of the problem that splits assembly time.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "framework/mechanics/Minimizer.h"

namespace sutura {

// Stopping criteria shared by the three minimisers (same meaning everywhere).
struct StoppingCriteria {
  // Converged when max_i |dE/dX_i| <= residualTolerance (N). Typical nodal forces of the
  // breast model are 1e-5..1e-2 N, so 1e-8 N is 1e-3..1e-6 of them.
  double residualTolerance = 1e-8;
  // Stop (stalled, not converged unless the residual test also holds) when the max-norm
  // of the last step in X is <= stepTolerance (m).
  double stepTolerance = 1e-12;
  // Stop (not converged) after this many iterations.
  int maxIterations = 200;
};

inline double maxNorm(const Vector& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }
inline bool allFinite(const Vector& v) { return v.allFinite(); }

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Wraps a problem, times every call and turns non-finite results into "infeasible",
// so that no NaN produced by a term can reach an iterate.
class TimedProblem {
 public:
  explicit TimedProblem(MinimizationProblem& p) : p_(p) {}
  int size() const { return p_.size(); }
  double value(const Vector& X) {
    Stopwatch w;
    double v = p_.value(X);
    seconds += w.seconds();
    ++valueCalls;
    return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
  }
  bool gradient(const Vector& X, Vector& g) {
    Stopwatch w;
    bool ok = p_.gradient(X, g) && g.allFinite();
    seconds += w.seconds();
    ++gradientCalls;
    return ok;
  }
  bool valueAndGradient(const Vector& X, double& v, Vector& g) {
    Stopwatch w;
    bool ok = p_.valueAndGradient(X, v, g) && std::isfinite(v) && g.allFinite();
    if (!ok) v = std::numeric_limits<double>::infinity();
    seconds += w.seconds();
    ++gradientCalls;
    return ok;
  }
  bool hessian(const Vector& X, SparseMatrix& H) {
    Stopwatch w;
    bool ok = p_.hessian(X, H);
    if (ok) {
      if (!H.isCompressed()) H.makeCompressed();
      for (int k = 0; k < H.nonZeros(); ++k)
        if (!std::isfinite(H.valuePtr()[k])) { ok = false; break; }
    }
    seconds += w.seconds();
    ++hessianCalls;
    return ok;
  }
  double minJacobian(const Vector& X) {
    Stopwatch w;
    double j = p_.minJacobian(X);
    seconds += w.seconds();
    return j;
  }
  double seconds = 0;  // assembly time, s
  long valueCalls = 0, gradientCalls = 0, hessianCalls = 0;

 private:
  MinimizationProblem& p_;
};

// "1.234e-05" style formatting for messages.
inline std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}

}  // namespace sutura
