#include "components/solvers/NewtonStepSolver.h"

#include <algorithm>

#include "components/solvers/SolverSupport.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sutura {

namespace {
constexpr double kSmallestShift = 1e-4, kLargestShift = 1e4;

// CHOLMOD 3's supernodal factorisation runs loops of large supernodes on a fixed number of
// OpenMP threads (CHOLMOD_OMP_NUM_THREADS, a build-time constant: 4), whatever
// OMP_NUM_THREADS says. With one thread wanted, this makes every parallel region inactive
// for the scope (max-active-levels 0), so those loops run on the caller's thread: the same
// factor, without thousands of thread wake-ups per factorisation (on the 20k cap: 9 000
// context switches and 15 % more CPU time, and more wall time on a loaded machine).
class SerialWhenOneThread {
 public:
#ifdef _OPENMP
  SerialWhenOneThread() : levels_(omp_get_max_active_levels()), serial_(omp_get_max_threads() == 1) {
    if (serial_) omp_set_max_active_levels(0);
  }
  ~SerialWhenOneThread() {
    if (serial_) omp_set_max_active_levels(levels_);
  }

 private:
  int levels_;
  bool serial_;
#endif
};
}  // namespace

NewtonStepSolver::NewtonStepSolver(NewtonStepOptions options) : options_(options), direct_(options.kind) {}

bool NewtonStepSolver::setHessian(const SparseMatrix& H) {
  Stopwatch w;
  H_ = &H;
  usingFallback_ = false;
  factorIsCurrent_ = false;
  setDiagonal();
  bool ok = true;
  if (!options_.reuseFactorization || !haveFactor_ || refactorNext_) ok = factorize(nextShiftToTry());
  stats_.seconds += w.seconds();
  return ok;
}

void NewtonStepSolver::setDiagonal() {
  const SparseMatrix& H = *H_;
  const double largest = H.rows() ? H.diagonal().cwiseAbs().maxCoeff() : 0.0;
  diagonal_ = H.diagonal().cwiseAbs().cwiseMax(1e-12 * largest);
}

bool NewtonStepSolver::useFallback() {
  if (!fallback_ || usingFallback_) return false;
  const SparseMatrix* replacement = fallback_();
  if (!replacement) return false;
  H_ = replacement;
  usingFallback_ = true;
  factorIsCurrent_ = false;
  shift_ = 0;
  ++stats_.fallbacks;
  setDiagonal();
  return true;
}

bool NewtonStepSolver::solve(const Vector& b, Vector& p) {
  Stopwatch w;
  lastError_.clear();
  if (firstRhsNorm_ == 0) firstRhsNorm_ = b.norm();
  bool ok = true;
  if (!factorIsCurrent_) {
    // Try a decade less shift than last time; CG's curvature test says if it is too little.
    const double tau = options_.shiftIndefinite ? nextShiftToTry() : 0.0;
    CgOutcome outcome = preconditionedCg(b, tau, p);
    // Not positive definite: the fallback's matrix, by CG on the same factor first.
    if (outcome == CgOutcome::NonPositiveCurvature && tau == 0 && useFallback())
      outcome = preconditionedCg(b, 0.0, p);
    if (outcome == CgOutcome::Converged) {
      shift_ = tau;
      stats_.seconds += w.seconds();
      return true;
    }
    // Non-positive curvature proved tau too small: the factorisation starts above it.
    const bool tooSmall = outcome == CgOutcome::NonPositiveCurvature && options_.shiftIndefinite;
    ok = factorize(tooSmall ? (tau == 0 ? kSmallestShift : 10 * tau) : tau);
  }
  if (ok) {
    ok = direct_.solve(b, p);
    if (!ok) lastError_ = "sparse solve failed (" + std::string(toString(options_.kind)) + ")";
  }
  stats_.seconds += w.seconds();
  return ok;
}

bool NewtonStepSolver::factorizeWith(double tau) {
  ++stats_.factorizations;
  const SerialWhenOneThread serial;
  if (tau == 0) return direct_.factorize(*H_);
  ++stats_.shiftedFactorizations;
  shifted_ = *H_;  // same pattern: the symbolic analysis is kept
  for (int i = 0; i < shifted_.rows(); ++i) shifted_.coeffRef(i, i) += tau * diagonal_[i];
  return direct_.factorize(shifted_);
}

double NewtonStepSolver::nextShiftToTry() const { return shift_ > kSmallestShift ? 0.1 * shift_ : 0.0; }

bool NewtonStepSolver::factorize(double from) {
  const bool shift = options_.shiftIndefinite && options_.kind != LinearSolverKind::Klu;
  direct_.setFallback(!shift);
  bool ok = false;
  if (!shift) {
    shift_ = 0;
    ok = factorizeWith(0);
    if (direct_.usedFallback() && fallbackNote_.empty())
      fallbackNote_ = std::string(toString(options_.kind)) +
                      ": Hessian not positive definite (first at nonlinear iteration " +
                      std::to_string(iteration_) + "); factorised by KLU (LU with pivoting) instead";
    if (!ok) lastError_ = direct_.lastError();
  } else {
    // From a decade below the last shift that worked (0 first), or above what CG proved too
    // small: Hessians change slowly between iterations, and every failed attempt costs a
    // factorisation.
    double tau = from;
    while (true) {
      ok = factorizeWith(tau);
      if (ok || !direct_.notPositiveDefinite()) break;  // done, or singular: no shift helps
      if (tau == 0 && useFallback()) continue;          // the fallback's matrix, unshifted
      tau = tau == 0 ? kSmallestShift : 10 * tau;
      if (tau > kLargestShift) break;
    }
    if (ok) {
      shift_ = tau;
      stats_.largestShift = std::max(stats_.largestShift, tau);
    } else {
      lastError_ = direct_.notPositiveDefinite()
                       ? std::string(toString(options_.kind)) +
                             ": Hessian not positive definite even shifted by 1e4 diag|H|"
                       : direct_.lastError();
    }
  }
  haveFactor_ = factorIsCurrent_ = ok;
  if (ok) refactorNext_ = false;
  return ok;
}

NewtonStepSolver::CgOutcome NewtonStepSolver::preconditionedCg(const Vector& b, double tau, Vector& p) {
  const SparseMatrix& H = *H_;
  const double bNorm = b.norm();
  p.setZero(b.size());
  if (bNorm == 0) return CgOutcome::Converged;
  double eta = options_.krylovTolerance;
  if (options_.inexact && firstRhsNorm_ > 0) eta = std::max(eta, std::min(1e-3, bNorm / firstRhsNorm_));
  Vector r = b, z, d, Ad;
  if (!direct_.solve(r, z)) return CgOutcome::Failed;
  d = z;
  double rz = r.dot(z);
  for (int k = 1; k <= options_.maxKrylovIterations; ++k) {
    Ad.noalias() = H * d;  // both triangles are stored
    if (tau > 0) Ad.noalias() += tau * diagonal_.cwiseProduct(d);
    const double curvature = d.dot(Ad);
    // Non-positive curvature: the (shifted) Hessian is not positive definite along d; a
    // factorisation (shifted, or KLU) decides what to do with it.
    if (!(curvature > 0) || !(rz > 0)) {
      stats_.krylovIterations += k;
      return CgOutcome::NonPositiveCurvature;
    }
    const double a = rz / curvature;
    p.noalias() += a * d;
    r.noalias() -= a * Ad;
    if (r.norm() <= eta * bNorm ||
        (options_.absoluteTolerance > 0 && maxNorm(r) <= options_.absoluteTolerance)) {
      stats_.krylovIterations += k;
      ++stats_.krylovSolves;
      // The factor is getting stale: refactorise at the next Hessian. Only past three quarters
      // of the budget: a factorisation costs about 30 to 40 CG iterations on the 20k and 96k
      // peer-benchmark caps (docs/studies/peers.md), and a fresh factor saved only a few
      // iterations per solve there (21 -> 16-18 at 96k).
      if (4 * k > 3 * options_.maxKrylovIterations) refactorNext_ = true;
      return CgOutcome::Converged;
    }
    if (!direct_.solve(r, z)) return CgOutcome::Failed;
    const double rzNext = r.dot(z);
    d = z + (rzNext / rz) * d;
    rz = rzNext;
  }
  stats_.krylovIterations += options_.maxKrylovIterations;
  return CgOutcome::TooManyIterations;
}

}  // namespace sutura
