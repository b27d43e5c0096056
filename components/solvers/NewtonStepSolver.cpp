#include "components/solvers/NewtonStepSolver.h"

#include "components/solvers/SolverSupport.h"

namespace sutura {

NewtonStepSolver::NewtonStepSolver(NewtonStepOptions options) : options_(options), direct_(options.kind) {}

bool NewtonStepSolver::setHessian(const SparseMatrix& H) {
  Stopwatch w;
  H_ = &H;
  factorIsCurrent_ = false;
  bool ok = true;
  if (!options_.reuseFactorization || !haveFactor_ || refactorNext_) ok = factorizeCurrent();
  stats_.seconds += w.seconds();
  return ok;
}

bool NewtonStepSolver::solve(const Vector& b, Vector& p) {
  Stopwatch w;
  lastError_.clear();
  bool ok = true;
  if (!factorIsCurrent_) {
    if (preconditionedCg(b, p)) {
      stats_.seconds += w.seconds();
      return true;
    }
    ok = factorizeCurrent();
  }
  if (ok) {
    ok = direct_.solve(b, p);
    if (!ok) lastError_ = "sparse solve failed (" + std::string(toString(options_.kind)) + ")";
  }
  stats_.seconds += w.seconds();
  return ok;
}

bool NewtonStepSolver::factorizeCurrent() {
  const bool shift = options_.shiftIndefinite && options_.kind != LinearSolverKind::Klu;
  direct_.setFallback(!shift);
  ++stats_.factorizations;
  const bool ok = shift ? factorizeShifted() : direct_.factorize(*H_);
  if (direct_.usedFallback() && fallbackNote_.empty())
    fallbackNote_ = std::string(toString(options_.kind)) + ": Hessian not positive definite (first at nonlinear iteration " +
                    std::to_string(iteration_) + "); factorised by KLU (LU with pivoting) instead";
  if (!ok) {
    if (lastError_.empty()) lastError_ = direct_.lastError();
    haveFactor_ = false;
    return false;
  }
  haveFactor_ = factorIsCurrent_ = true;
  refactorNext_ = false;
  return true;
}

bool NewtonStepSolver::factorizeShifted() {
  const SparseMatrix& H = *H_;
  if (direct_.factorize(H)) return true;
  if (!direct_.notPositiveDefinite()) return false;  // singular or broken: no shift helps
  const Vector diagonal = H.diagonal().cwiseAbs().cwiseMax(1e-12 * H.diagonal().cwiseAbs().maxCoeff());
  SparseMatrix shifted;
  // Start one decade below the last shift that worked: Hessians change slowly between
  // iterations, and every failed attempt costs a factorisation.
  for (double tau = std::max(1e-4, 0.1 * lastShift_); tau <= 1e4; tau *= 10) {
    shifted = H;  // same pattern: the symbolic analysis is kept
    for (int i = 0; i < shifted.rows(); ++i) shifted.coeffRef(i, i) += tau * diagonal[i];
    ++stats_.factorizations;
    ++stats_.shiftedFactorizations;
    if (direct_.factorize(shifted)) {
      lastShift_ = tau;
      stats_.largestShift = std::max(stats_.largestShift, tau);
      return true;
    }
  }
  lastError_ = std::string(toString(options_.kind)) + ": Hessian not positive definite even shifted by 1e4 diag|H|";
  return false;
}

bool NewtonStepSolver::preconditionedCg(const Vector& b, Vector& p) {
  const SparseMatrix& H = *H_;
  const double bNorm = b.norm();
  p.setZero(b.size());
  if (bNorm == 0) return true;
  Vector r = b, z, d, Hd;
  if (!direct_.solve(r, z)) return false;
  d = z;
  double rz = r.dot(z);
  for (int k = 1; k <= options_.maxKrylovIterations; ++k) {
    Hd.noalias() = H * d;  // both triangles are stored
    const double curvature = d.dot(Hd);
    // Non-positive curvature: H is not positive definite along d; a factorisation (shifted,
    // or KLU) decides what to do with it.
    if (!(curvature > 0) || !(rz > 0)) {
      stats_.krylovIterations += k;
      return false;
    }
    const double a = rz / curvature;
    p.noalias() += a * d;
    r.noalias() -= a * Hd;
    if (r.norm() <= options_.krylovTolerance * bNorm) {
      stats_.krylovIterations += k;
      ++stats_.krylovSolves;
      if (2 * k > options_.maxKrylovIterations) refactorNext_ = true;  // the factor is getting stale
      return true;
    }
    if (!direct_.solve(r, z)) return false;
    const double rzNext = r.dot(z);
    d = z + (rzNext / rz) * d;
    rz = rzNext;
  }
  stats_.krylovIterations += options_.maxKrylovIterations;
  return false;
}

}  // namespace sutura
