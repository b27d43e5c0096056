#pragma once
// Small pieces every minimiser shares: stopping criteria in physical units, norms,
// a stopwatch and an instrumented view of the problem that splits assembly time.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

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
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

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
        if (!std::isfinite(H.valuePtr()[k])) {
          ok = false;
          break;
        }
    }
    seconds += w.seconds();
    ++hessianCalls;
    return ok;
  }
  bool hessianBlock(const Vector& X, const std::vector<int>& unknowns, SparseMatrix& H) {
    Stopwatch w;
    bool ok = p_.hessianBlock(X, unknowns, H);
    if (ok && !H.isCompressed()) H.makeCompressed();
    for (std::size_t a = 0; ok && a < unknowns.size(); ++a)  // the block's columns: what is read
      for (SparseMatrix::InnerIterator e(H, unknowns[a]); e; ++e)
        if (!std::isfinite(e.value())) {
          ok = false;
          break;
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
  bool setHessianProjection(bool project, const std::vector<std::string>& terms) {
    return p_.setHessianProjection(project, terms);
  }
  double seconds = 0;  // assembly time, s
  long valueCalls = 0, gradientCalls = 0, hessianCalls = 0;

 private:
  MinimizationProblem& p_;
};

// Builds one IterationRecord per iteration, appends it to the report's history and tells
// the observer: what every minimiser does after each iteration.
class IterationLog {
 public:
  IterationLog(TimedProblem& problem, SolveReport& report, const IterationObserver& observe,
               const Stopwatch& clock)
      : problem_(problem), report_(report), observe_(observe), clock_(clock) {}
  void record(int iteration, const Vector& X, double energy, double residualNorm, double stepNorm) {
    IterationRecord r;
    r.iteration = iteration;
    r.energy = energy;
    r.residualNorm = residualNorm;
    r.stepNorm = stepNorm;
    r.minJacobian = problem_.minJacobian(X);
    r.elapsedSeconds = clock_.seconds();
    report_.history.push_back(r);
    report_.iterations = iteration;
    if (observe_) observe_(r);
  }

 private:
  TimedProblem& problem_;
  SolveReport& report_;
  const IterationObserver& observe_;
  const Stopwatch& clock_;
};

// "1.234e-05" style formatting for messages.
inline std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}

// "1.23" style (digits after the point) for seconds in messages.
inline std::string fixed(double v, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// "; last residuals 1.2e-03, 4.5e-04, 9.9e-05 N" (the last three iterations), for the
// message of a solve that did not converge; "" without history.
inline std::string lastResiduals(const SolveReport& report) {
  std::string s;
  const std::size_t n = report.history.size(), from = n > 3 ? n - 3 : 0;
  for (std::size_t k = from; k < n; ++k) s += (s.empty() ? "" : ", ") + sci(report.history[k].residualNorm);
  return s.empty() ? s : "; last residuals " + s + " N";
}

// What the first-order minimisers (conjugate gradients, dynamic relaxation) set up first,
// and how their solves end: the report named after the solver, its clock, the timed
// problem and the iteration log.
struct MinimizerRun {
  MinimizerRun(const char* solver, MinimizationProblem& p, const IterationObserver& observe)
      : problem(p), log(problem, report, observe, clock) {
    report.solver = solver;
  }
  // The report of a solve that ends at energy E with gradient g (empty: none, residual
  // +infinity); a solve that did not converge also gets its last residuals.
  SolveReport finish(bool converged, std::string message, double E, const Vector& g) {
    report.converged = converged;
    report.energy = E;
    report.residualNorm = g.size() ? maxNorm(g) : std::numeric_limits<double>::infinity();
    report.message = std::move(message);
    if (!converged) report.message += lastResiduals(report);
    report.seconds = clock.seconds();
    report.assemblySeconds = problem.seconds;
    return report;
  }
  SolveReport report;
  Stopwatch clock;
  TimedProblem problem;  // declared after report and clock: the log refers to all three
  IterationLog log;
};

}  // namespace sutura
