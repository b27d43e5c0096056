#pragma once
// Solves the Newton system of one nonlinear iteration, given the Hessian H of the current
// iterate, in one of two ways:
//   - direct: factorise H (CHOLMOD, KLU or LDLT; the symbolic analysis is kept per
//     pattern) and solve;
//   - reused factorisation: conjugate gradients on H preconditioned by the factorisation of
//     an earlier Hessian, refactorising only when CG does not reach its tolerance within
//     `maxKrylovIterations` or meets non-positive curvature. Hessians change slowly
//     between Newton iterations, so a factor of a nearby H is a good preconditioner, and a
//     CG iteration (a triangular solve pair and a product with H) costs a few percent of a
//     factorisation of a 3D stiffness matrix. The CG tolerance follows the residual
//     (inexact Newton, Dembo-Eisenstat-Steihaug): |H p - b| <= eta |b| with
//     eta = min(1e-3, |b| / |b_first|), floored at krylovTolerance, so that steps are
//     cheap far from the solution and exact near it (superlinear convergence); and it
//     stops once |H p - b|_inf is below `absoluteTolerance` (the Newton solvers pass a
//     tenth of their own tolerance on |grad E|_inf: the step cannot do better than that).
// With `shiftIndefinite`, the system is (H + tau diag|H|) p = b with the smallest tau in
// 0, 1e-4, 1e-3, ..., 1e4 that makes it positive definite (a Levenberg-Marquardt-like
// modified Newton step), so that p is a descent direction of the energy. With a reused
// factorisation, tau is first tried a decade below the last one by CG itself (non-positive
// curvature tells that it is too small), so that an indefinite stretch of iterations costs
// no failed factorisations.
// With an indefinite fallback (setIndefiniteFallback), a Hessian found not positive
// definite (a failed Cholesky, or CG meeting non-positive curvature) is replaced by the
// fallback's matrix (the element-projected Hessian of the same iterate, PSD by
// construction) before any shift is tried.
//
// With kind amg (or auto on a system of at least kAutoAmgUnknowns unknowns), every system
// is solved by CG preconditioned with an algebraic multigrid V-cycle (AmgPreconditioner,
// Hypre BoomerAMG): memory and time grow about linearly with the unknowns, where a
// Cholesky factor of a 3D mesh grows like n^(4/3) in memory and n^2 in time. The AMG setup
// plays the factorisation's part: it is redone per Hessian, or, with reuseAmgHierarchy,
// kept across Hessians while CG stays fast (redone when CG needs more than twice the
// iterations per decade of residual reduction it took right after the setup, plus 2). The tolerance is the
// same (inexact Newton). AMG cannot tell an indefinite matrix at setup: CG meeting non-positive curvature
// does, and then (shiftIndefinite) the shift tau goes up a decade (1e-4 first) and the hierarchy is rebuilt
// for H + tau diag|H|; without shiftIndefinite the solve fails and says so.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "components/solvers/AmgPreconditioner.h"
#include "components/solvers/SparseDirectSolver.h"
#include "framework/mechanics/Minimizer.h"

namespace sutura {

struct NewtonStepOptions {
  LinearSolverKind kind = LinearSolverKind::Cholmod;
  bool shiftIndefinite = false;
  bool reuseFactorization = false;
  // Reused factorisation: CG stops at |H p - b|_2 <= eta |b|_2, eta as above when
  // `inexact`, else eta = krylovTolerance.
  bool inexact = true;
  double krylovTolerance = 1e-10;
  int maxKrylovIterations = 40;
  // Reused factorisation: CG also stops once |H p - b|_inf <= absoluteTolerance (0: never).
  // H p - b is the first-order change of the gradient at the new iterate, so iterating
  // below a fraction of the nonlinear solve's own tolerance on |grad E|_inf buys nothing.
  double absoluteTolerance = 0;
  // amg: keep a hierarchy across Hessians while CG stays fast (as reuseFactorization does
  // for a factor). Off: a setup per Hessian, measured faster at 1M tetrahedra (216 s against
  // 526 s for the symmetric scene; docs/studies/speed.md, "A million tetrahedra") and at par at
  // 113k. reuseFactorization does not apply to amg.
  bool reuseAmgHierarchy = false;
  // amg: CG iterations allowed per system (a fresh hierarchy that needs more fails).
  int maxAmgIterations = 1000;
  // amg: the displacement component (0, 1, 2) of each unknown for systems AMG
  // (unknownComponents(), AmgPreconditioner.h); empty: scalar AMG.
  std::vector<int> components;
};

// One trust-region step (NewtonStepSolver::solveInTrustRegion).
struct TrustRegionStep {
  double normM = 0;                // |p|_M
  double modelChange = 0;          // m(p) = -b.p + p.H p / 2, J (negative: the model decreases)
  bool onBoundary = false;         // |p|_M = radius (stopped there)
  bool negativeCurvature = false;  // CG met d.H d <= 0 and followed d to the boundary
  int cgIterations = 0;
};

struct NewtonStepStatistics {
  long factorizations = 0;                            // numerical factorisations, shifted ones included
  long shiftedFactorizations = 0;                     // factorisations of H + tau diag|H|
  double largestShift = 0;                            // largest tau used
  long krylovSolves = 0;                              // solves done by CG with a reused factorisation
  long krylovIterations = 0;                          // CG iterations in all
  long fallbacks = 0;                                 // Hessians replaced by the indefinite fallback's matrix
  double seconds = 0;                                 // factorisations and solves, s
  double setupSeconds = 0;                            // of which factorisations or AMG setups, s
  LinearSolverKind kind = LinearSolverKind::Cholmod;  // what was used (auto resolved)
  long amgSetups = 0;  // AMG hierarchies built (also counted in factorizations)
  // The linear solver's own size, largest over the solve: nonzeros of the factor (direct)
  // or of the AMG hierarchy (operators and interpolations of all levels).
  long solverNonzeros = 0;
  int amgLevels = 0;                 // last hierarchy
  double amgOperatorComplexity = 0;  // last hierarchy: sum nnz(A_l) / nnz(A_0)
};

// The linear solver's part of a solve report (used, CG iterations, setup time, size).
inline void reportLinearSolver(const NewtonStepStatistics& st, SolveReport& report) {
  report.linearSolveSeconds = st.seconds;
  report.factorizations = st.factorizations;
  report.linearSolver = toString(st.kind);
  report.krylovIterations = st.krylovIterations;
  report.linearSetupSeconds = st.setupSeconds;
  report.linearSolverNonzeros = st.solverNonzeros;
}

class NewtonStepSolver {
 public:
  explicit NewtonStepSolver(NewtonStepOptions options);
  // The Hessian of the new iterate. It must stay alive and unchanged until the next call
  // (solve() multiplies by it). Factorises it now unless a reused factorisation may do.
  // Returns false when it cannot be factorised; lastError() says why.
  bool setHessian(const SparseMatrix& H);
  // p with (H + shift() diag|H|) p = b.
  bool solve(const Vector& b, Vector& p);
  double shift() const { return shift_; }
  // Trust region (Steihaug-Toint truncated CG): p approximately minimising the model
  // m(p) = -b.p + 1/2 p.H p over |p|_M <= radius, with the norm |p|_M = sqrt(p.M p) of the
  // preconditioner M: the factor or hierarchy of H + tau diag|H| (tau >= 0 the smallest
  // shift on the ladder that makes it positive definite; an earlier Hessian's with a reused
  // factorisation). CG runs on H itself, unshifted, and stops at the inexact-Newton tolerance,
  // on the boundary, or at a direction of non-positive curvature, which it follows to the
  // boundary: where H is indefinite the step uses that direction instead of shifting it away.
  // With M = H (positive definite, fresh factor), the first CG iterate is the Newton step.
  // radius = infinity: no bound, except along a direction of non-positive curvature, which
  // is followed to |M^-1 b|_M (the norm of the preconditioned step).
  bool solveInTrustRegion(const Vector& b, double radius, Vector& p, TrustRegionStep& step);
  // The matrix to use instead of a Hessian that is not positive definite, for the same
  // iterate (null when it cannot be had); it must stay alive until the next setHessian().
  void setIndefiniteFallback(std::function<const SparseMatrix*()> fallback) {
    fallback_ = std::move(fallback);
  }

  const NewtonStepStatistics& statistics() const { return stats_; }
  const std::string& lastError() const { return lastError_; }
  // Set once when a non-positive-definite Hessian was handed to KLU (no shift).
  const std::string& fallbackNote() const { return fallbackNote_; }
  void setIteration(long k) { iteration_ = k; }  // for the fallback note
  // amg: the hierarchies are of systems AMG (a component per unknown), not scalar.
  bool amgComponents() const { return amg_ && int(options_.components.size()) == (H_ ? H_->rows() : -1); }

 private:
  // H + tau diag|H| with tau searched upwards from `from` (shiftIndefinite), or H.
  bool factorize(double from);
  bool factorizeWith(double tau);
  // CG on H + tau diag|H| preconditioned by the current factor.
  enum class CgOutcome { Converged, NonPositiveCurvature, TooManyIterations, Failed };
  CgOutcome preconditionedCg(const Vector& b, double tau, Vector& p);
  double nextShiftToTry() const;
  // The shift to try after CG met non-positive curvature at tau: the next decade of the
  // ladder above the shift that curvature proved necessary.
  double shiftAbove(double tau) const;
  // Replaces H_ by the fallback's matrix once per Hessian; false when there is none.
  bool useFallback();
  void setDiagonal();  // diagonal_ of H_
  // amg: the hierarchy of H + tau diag|H|; the solve by AMG-CG.
  bool setupAmg(double tau);
  bool setupAmgFrom(double tau);  // setupAmg(tau), the shift raised while the setup fails
  bool solveAmg(const Vector& b, Vector& p);
  bool precondition(const Vector& r, Vector& z);
  double relativeTolerance(double bNorm);  // CG's eta for a right-hand side of norm bNorm
  int iterationBudget(double eta) const;
  enum class SteihaugOutcome { Done, TooManyIterations, PreconditionerIndefinite, Failed };
  SteihaugOutcome steihaugCg(const Vector& b, double radius, Vector& p, TrustRegionStep& step);

  NewtonStepOptions options_;
  SparseDirectSolver direct_;
  std::unique_ptr<AmgPreconditioner> amg_;  // amg (auto resolved at the first Hessian)
  bool kindResolved_ = false;
  double amgShift_ = 0;      // tau of the current hierarchy
  double amgBaseline_ = -1;  // CG iterations per decade of the first solve after the last setup
  double lastEta_ = 1;       // relative tolerance of the last CG
  const SparseMatrix* H_ = nullptr;
  Vector diagonal_;  // diag|H| of the current Hessian (the shift's scale)
  SparseMatrix shifted_;
  std::function<const SparseMatrix*()> fallback_;
  bool usingFallback_ = false;    // H_ is the fallback's matrix
  bool factorIsCurrent_ = false;  // the factor is of the current H (+ shift)
  bool haveFactor_ = false;
  bool refactorNext_ = false;  // the last CG was slow: refactorise at the next Hessian
  double shift_ = 0;           // tau of the current system
  // Where CG met non-positive curvature along d: the tau making d's curvature zero,
  // -d'Hd / d'diag|H|d; every smaller shift leaves H + tau diag|H| indefinite.
  double zeroCurvatureShift_ = 0;
  double firstRhsNorm_ = 0;
  long iteration_ = 0;
  NewtonStepStatistics stats_;
  std::string lastError_, fallbackNote_;
};

}  // namespace sutura
