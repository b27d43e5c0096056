#include "components/solvers/NewtonStepSolver.h"

#include <algorithm>
#include <cmath>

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

NewtonStepSolver::NewtonStepSolver(NewtonStepOptions options)
    : options_(std::move(options)),
      direct_(isDirect(options_.kind) ? options_.kind : LinearSolverKind::Cholmod) {
  stats_.kind = options_.kind;
}

bool NewtonStepSolver::setHessian(const SparseMatrix& H) {
  Stopwatch w;
  H_ = &H;
  usingFallback_ = false;
  factorIsCurrent_ = false;
  setDiagonal();
  if (!kindResolved_) {
    // auto: by the size of the first system (the pattern, hence the size, stays).
    stats_.kind = resolveLinearSolver(options_.kind, H.rows());
    if (stats_.kind == LinearSolverKind::Amg) amg_ = std::make_unique<AmgPreconditioner>();
    kindResolved_ = true;
  }
  bool ok = true;
  if (amg_) {
    if (!options_.reuseAmgHierarchy || !amg_->ready() || refactorNext_)
      ok = setupAmgFrom(options_.shiftIndefinite ? nextShiftToTry() : 0.0);
  } else if (!options_.reuseFactorization || !haveFactor_ || refactorNext_) {
    ok = factorize(nextShiftToTry());
  }
  stats_.seconds += w.seconds();
  return ok;
}

bool NewtonStepSolver::setupAmg(double tau) {
  Stopwatch w;
  ++stats_.factorizations;
  ++stats_.amgSetups;
  const SparseMatrix* A = H_;
  if (tau > 0) {
    ++stats_.shiftedFactorizations;
    shifted_ = *H_;
    for (int i = 0; i < shifted_.rows(); ++i) shifted_.coeffRef(i, i) += tau * diagonal_[i];
    A = &shifted_;
  }
  const std::vector<int>& components =
      int(options_.components.size()) == H_->rows() ? options_.components : std::vector<int>{};
  const bool ok = amg_->setup(*A, components);
  if (!ok) lastError_ = amg_->lastError();
  amgShift_ = tau;
  amgBaseline_ = -1;
  factorIsCurrent_ = ok;
  refactorNext_ = false;
  if (ok) {
    const AmgStatistics& a = amg_->statistics();
    stats_.solverNonzeros = std::max(stats_.solverNonzeros, a.hierarchyNonzeros);
    stats_.amgLevels = a.levels;
    stats_.amgOperatorComplexity = a.operatorComplexity;
  }
  stats_.setupSeconds += w.seconds();
  return ok;
}

// BoomerAMG may refuse to coarsen an indefinite matrix (a setup error rather than a poor
// V-cycle); with shifts allowed, the next shift up is tried instead of failing the solve.
bool NewtonStepSolver::setupAmgFrom(double tau) {
  bool ok = setupAmg(tau);
  while (!ok && options_.shiftIndefinite) {
    tau = tau == 0 ? kSmallestShift : 10 * tau;
    if (tau > kLargestShift) break;
    ok = setupAmg(tau);
  }
  return ok;
}

bool NewtonStepSolver::precondition(const Vector& r, Vector& z) {
  return amg_ ? amg_->apply(r, z) : direct_.solve(r, z);
}

// AMG-CG: the hierarchy may be of an earlier Hessian (reuse) or of another shift; CG tells
// when it must be rebuilt (too slow) or the shift raised (non-positive curvature).
bool NewtonStepSolver::solveAmg(const Vector& b, Vector& p) {
  double tau = factorIsCurrent_ ? amgShift_ : (options_.shiftIndefinite ? nextShiftToTry() : 0.0);
  while (true) {
    const long before = stats_.krylovIterations;
    const CgOutcome outcome = preconditionedCg(b, tau, p);
    const long iterations = stats_.krylovIterations - before;
    if (outcome == CgOutcome::Converged) {
      shift_ = tau;
      stats_.largestShift = std::max(stats_.largestShift, tau);
      // CG iterations per decade of residual reduction: the inexact tolerance changes from
      // one system to the next, the rate is what a stale hierarchy degrades.
      const double rate = double(iterations) / std::max(1.0, -std::log10(lastEta_));
      if (factorIsCurrent_ && amgBaseline_ < 0) amgBaseline_ = rate;
      if (amgBaseline_ >= 0 && rate > 2 * amgBaseline_ + 2) refactorNext_ = true;
      if (!factorIsCurrent_ && amgBaseline_ < 0) refactorNext_ = true;  // no baseline yet
      return true;
    }
    if (outcome == CgOutcome::Failed) {
      lastError_ = "amg: the V-cycle failed (" + amg_->lastError() + ")";
      return false;
    }
    if (outcome == CgOutcome::NonPositiveCurvature) {
      if (tau == 0 && useFallback()) {  // the fallback's (PSD) matrix, its own hierarchy
        if (!setupAmg(0.0)) return false;
        continue;
      }
      if (!options_.shiftIndefinite) {
        lastError_ =
            "amg: the Hessian is not positive definite (CG met non-positive curvature) and this strategy "
            "does not shift it: use strategy energy, or a direct linearSolver";
        return false;
      }
      tau = shiftAbove(tau);
      if (tau > kLargestShift) {
        lastError_ = "amg: Hessian not positive definite even shifted by 1e4 diag|H|";
        return false;
      }
      // A hierarchy that preconditioned an earlier (positive definite) system well is
      // tried on the larger shift first: CG's iteration cap for a stale hierarchy says soon
      // enough when it no longer does.
      if (options_.reuseAmgHierarchy && amgBaseline_ >= 0) {
        factorIsCurrent_ = false;
        continue;
      }
      if (!setupAmgFrom(tau)) return false;
      tau = amgShift_;
      continue;
    }
    // Too many iterations: rebuild a hierarchy that is not of this very matrix, else give up.
    if (!factorIsCurrent_ || amgShift_ != tau) {
      if (!setupAmgFrom(tau)) return false;
      tau = amgShift_;
      continue;
    }
    lastError_ = "amg: CG did not reach its tolerance in " + std::to_string(options_.maxAmgIterations) +
                 " iterations on a fresh hierarchy";
    return false;
  }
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
  if (amg_) {
    const bool done = solveAmg(b, p);
    stats_.seconds += w.seconds();
    return done;
  }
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
    ok = factorize(tooSmall ? shiftAbove(tau) : tau);
  }
  if (ok) {
    ok = direct_.solve(b, p);
    if (!ok) lastError_ = "sparse solve failed (" + std::string(toString(options_.kind)) + ")";
  }
  stats_.seconds += w.seconds();
  return ok;
}

bool NewtonStepSolver::factorizeWith(double tau) {
  Stopwatch w;
  ++stats_.factorizations;
  const SerialWhenOneThread serial;
  bool ok;
  if (tau == 0) {
    ok = direct_.factorize(*H_);
  } else {
    ++stats_.shiftedFactorizations;
    shifted_ = *H_;  // same pattern: the symbolic analysis is kept
    for (int i = 0; i < shifted_.rows(); ++i) shifted_.coeffRef(i, i) += tau * diagonal_[i];
    ok = direct_.factorize(shifted_);
  }
  if (ok) stats_.solverNonzeros = std::max(stats_.solverNonzeros, direct_.factorNonzeros());
  stats_.setupSeconds += w.seconds();
  return ok;
}

// The decades are products of 0.1 and 10, so 1e-4 may come out a rounding above 1e-4: the
// ladder's last rung is kSmallestShift, and below it the next try is no shift at all.
double NewtonStepSolver::nextShiftToTry() const { return shift_ > 1.5 * kSmallestShift ? 0.1 * shift_ : 0.0; }

// The ladder's decades (1e-4, 1e-3, ...) are kept, so the shift that succeeds is the one the
// ladder would have reached; only the rungs that curvature already ruled out are skipped
// (each would cost an AMG setup or a factorisation, and CG iterations, to fail).
double NewtonStepSolver::shiftAbove(double tau) const {
  double next = tau == 0 ? kSmallestShift : 10 * tau;
  while (next <= zeroCurvatureShift_ && next <= kLargestShift) next *= 10;
  return next;
}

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

// Inexact Newton (Dembo-Eisenstat-Steihaug): |H p - b| <= eta |b| with
// eta = min(1e-3, |b| / |b_first|), floored at krylovTolerance; krylovTolerance when exact.
double NewtonStepSolver::relativeTolerance(double bNorm) {
  double eta = options_.krylovTolerance;
  if (options_.inexact && firstRhsNorm_ > 0) eta = std::max(eta, std::min(1e-3, bNorm / firstRhsNorm_));
  lastEta_ = eta;
  return eta;
}

// CG iterations allowed for one system; a stale AMG hierarchy gets at most 3x the iterations
// per decade it took when fresh (+ 20).
int NewtonStepSolver::iterationBudget(double eta) const {
  int budget = amg_ ? options_.maxAmgIterations : options_.maxKrylovIterations;
  if (amg_ && !factorIsCurrent_ && amgBaseline_ >= 0)
    budget = std::min(budget, int(3 * amgBaseline_ * std::max(1.0, -std::log10(eta))) + 20);
  return budget;
}

bool NewtonStepSolver::solveInTrustRegion(const Vector& b, double radius, Vector& p, TrustRegionStep& step) {
  Stopwatch w;
  lastError_.clear();
  if (firstRhsNorm_ == 0) firstRhsNorm_ = b.norm();
  // M must be positive definite: a factor is (shifted until it is); a hierarchy is set up on
  // the shift of the last step and raised when a V-cycle turns out indefinite.
  bool ok = true;
  if (amg_ && !amg_->ready()) ok = setupAmgFrom(nextShiftToTry());
  if (!amg_ && !haveFactor_) ok = factorize(nextShiftToTry());
  while (ok) {
    const SteihaugOutcome outcome = steihaugCg(b, radius, p, step);
    if (outcome == SteihaugOutcome::Done) break;
    if (outcome == SteihaugOutcome::Failed) {
      lastError_ = amg_ ? "amg: the V-cycle failed (" + amg_->lastError() + ")"
                        : "sparse solve failed (" + std::string(toString(options_.kind)) + ")";
      ok = false;
      break;
    }
    if (outcome == SteihaugOutcome::PreconditionerIndefinite) {
      // Only a hierarchy can be (a Cholesky factor is positive definite by construction).
      const double tau = amgShift_ == 0 ? kSmallestShift : 10 * amgShift_;
      if (!amg_ || tau > kLargestShift) {
        lastError_ = "trust region: no positive definite preconditioner (shifted up to 1e4 diag|H|)";
        ok = false;
        break;
      }
      ok = setupAmgFrom(tau);
      continue;
    }
    // Too many CG iterations: a preconditioner of an earlier Hessian is rebuilt for this one;
    // with a fresh one, CG's last iterate is the step (the model decreased at every iterate).
    if (factorIsCurrent_) break;
    ok = amg_ ? setupAmg(amgShift_) : factorize(nextShiftToTry());
  }
  if (ok) {
    if (amg_) shift_ = amgShift_;
    stats_.largestShift = std::max(stats_.largestShift, shift_);
  }
  stats_.seconds += w.seconds();
  return ok;
}

NewtonStepSolver::SteihaugOutcome NewtonStepSolver::steihaugCg(const Vector& b, double radius, Vector& p,
                                                               TrustRegionStep& step) {
  const SparseMatrix& H = *H_;
  step = TrustRegionStep{};
  p.setZero(b.size());
  const double bNorm = b.norm();
  if (bNorm == 0) return SteihaugOutcome::Done;
  const double eta = relativeTolerance(bNorm);
  Vector r = b, z, d, Ad;
  if (!precondition(r, z)) return SteihaugOutcome::Failed;
  double rz = r.dot(z);
  if (!(rz > 0)) return SteihaugOutcome::PreconditionerIndefinite;
  d = z;
  // |p|_M^2, p.M d and d.M d by recurrences (Conn, Gould & Toint, Trust-Region Methods, 7.5.1):
  // M itself is never applied, only its inverse.
  double pMp = 0, pMd = 0, dMd = rz;
  const bool bounded = std::isfinite(radius);
  const double curvatureRadius = bounded ? radius : std::sqrt(rz);
  // p + sigma d on |.|_M = delta, sigma >= 0 (pMp <= delta^2: the root is real and >= 0).
  auto toBoundary = [&](double delta) {
    const double c = pMp - delta * delta;
    const double sigma = (-pMd + std::sqrt(std::max(0.0, pMd * pMd - dMd * c))) / dMd;
    p.noalias() += sigma * d;
    step.onBoundary = true;
    step.normM = delta;
  };
  auto finish = [&](SteihaugOutcome outcome, int k) {
    stats_.krylovIterations += k;
    ++stats_.krylovSolves;
    step.cgIterations = k;
    step.modelChange = -b.dot(p) + 0.5 * p.dot(H * p);
    return outcome;
  };
  const int maxIterations = iterationBudget(eta);
  for (int k = 1; k <= maxIterations; ++k) {
    Ad.noalias() = H * d;
    const double curvature = d.dot(Ad);
    // A hierarchy is only a valid (positive definite) preconditioner when the matrix it was
    // built on is: non-positive curvature of H + tau diag|H| along d proves that one is not,
    // and its V-cycle may then be close to singular (steps of metres at a small |p|_M). The
    // shift goes up instead. A Cholesky factor needs no such test: it exists only when its
    // matrix is positive definite.
    if (amg_ && !(curvature + amgShift_ * d.dot(diagonal_.cwiseProduct(d)) > 0)) {
      stats_.krylovIterations += k;
      return SteihaugOutcome::PreconditionerIndefinite;
    }
    if (!(curvature > 0)) {  // the model is unbounded below along d: to the boundary
      step.negativeCurvature = true;
      toBoundary(std::max(curvatureRadius, std::sqrt(pMp)));
      return finish(SteihaugOutcome::Done, k);
    }
    const double alpha = rz / curvature;
    const double pMpNext = pMp + 2 * alpha * pMd + alpha * alpha * dMd;
    if (bounded && pMpNext >= radius * radius) {
      toBoundary(radius);
      return finish(SteihaugOutcome::Done, k);
    }
    p.noalias() += alpha * d;
    r.noalias() -= alpha * Ad;
    pMp = pMpNext;
    step.normM = std::sqrt(pMp);
    if (r.norm() <= eta * bNorm ||
        (options_.absoluteTolerance > 0 && maxNorm(r) <= options_.absoluteTolerance)) {
      if (!amg_ && 4 * k > 3 * maxIterations) refactorNext_ = true;  // as in preconditionedCg
      return finish(SteihaugOutcome::Done, k);
    }
    if (!precondition(r, z)) return SteihaugOutcome::Failed;
    const double rzNext = r.dot(z);
    if (!(rzNext > 0)) return SteihaugOutcome::PreconditionerIndefinite;
    const double beta = rzNext / rz;
    pMd = beta * (pMd + alpha * dMd);
    dMd = rzNext + beta * beta * dMd;
    d = z + beta * d;
    rz = rzNext;
  }
  refactorNext_ = true;
  return finish(SteihaugOutcome::TooManyIterations, maxIterations);
}

NewtonStepSolver::CgOutcome NewtonStepSolver::preconditionedCg(const Vector& b, double tau, Vector& p) {
  const SparseMatrix& H = *H_;
  const double bNorm = b.norm();
  p.setZero(b.size());
  if (bNorm == 0) return CgOutcome::Converged;
  const double eta = relativeTolerance(bNorm);
  Vector r = b, z, d, Ad;
  if (!precondition(r, z)) return CgOutcome::Failed;
  d = z;
  double rz = r.dot(z);
  const int maxIterations = iterationBudget(eta);
  for (int k = 1; k <= maxIterations; ++k) {
    Ad.noalias() = H * d;  // both triangles are stored
    if (tau > 0) Ad.noalias() += tau * diagonal_.cwiseProduct(d);
    const double curvature = d.dot(Ad);
    // Non-positive curvature: the (shifted) Hessian is not positive definite along d; a
    // factorisation (shifted, or KLU) decides what to do with it.
    if (!(curvature > 0) || !(rz > 0)) {
      stats_.krylovIterations += k;
      const double dDd = d.dot(diagonal_.cwiseProduct(d));
      zeroCurvatureShift_ = curvature <= 0 && dDd > 0 ? tau - curvature / dDd : 0.0;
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
      if (!amg_ && 4 * k > 3 * maxIterations) refactorNext_ = true;
      return CgOutcome::Converged;
    }
    if (!precondition(r, z)) return CgOutcome::Failed;
    const double rzNext = r.dot(z);
    d = z + (rzNext / rz) * d;
    rz = rzNext;
  }
  stats_.krylovIterations += maxIterations;
  return CgOutcome::TooManyIterations;
}

}  // namespace sutura
