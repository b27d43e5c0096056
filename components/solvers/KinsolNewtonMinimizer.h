#pragma once
// Newton's method on grad E(X) = 0 with SUNDIALS KINSOL (6.x), sparse direct linear solves
// (CHOLMOD Cholesky, or KLU) on the assembled reduced Hessian.
#include <string>
#include <vector>

#include "components/solvers/LocalRelaxation.h"
#include "components/solvers/NewtonStepSolver.h"
#include "components/solvers/SolverSupport.h"
#include "components/solvers/SparseDirectSolver.h"
#include "framework/base/EnumWords.h"

namespace sutura {

enum class KinsolStrategy {
  LineSearch,   // KIN_LINESEARCH: Newton + backtracking on 1/2 |grad E|^2 (default)
  None,         // KIN_NONE: full Newton steps (halved only when a trial point is infeasible)
  Energy,       // KIN_NONE on the Newton step scaled by a backtracking line search on the
                // energy (EnergyLineSearch.h: feasible, Armijo), the Hessian shifted where it is
                // not positive definite (NewtonStepSolver.h) so that the step goes downhill
  Picard,       // KIN_PICARD: X <- X - L^-1 grad E(X), Anderson-accelerated; L the Hessian as KINSOL
                // refreshes it (KINSOL 6.4 asked for it every iteration in our tests, whatever maxSetupCalls)
  FixedPoint,   // KIN_FP: X <- X - D^-1 grad E(X), D = Gershgorin diagonal of H(X0), Anderson-accelerated
  TrustRegion,  // trust-region Newton with Steihaug-Toint CG (TrustRegionNewton.h); KINSOL not used
};
SUTURA_ENUM_WORDS(KinsolStrategy, {KinsolStrategy::LineSearch, "linesearch"}, {KinsolStrategy::None, "none"},
                  {KinsolStrategy::Energy, "energy"}, {KinsolStrategy::Picard, "picard"},
                  {KinsolStrategy::FixedPoint, "fixedpoint"}, {KinsolStrategy::TrustRegion, "trustregion"})
inline const char* toString(KinsolStrategy s) { return enumWord(s); }

// The matrix of the Newton systems (the gradient is always exact, so is the answer).
enum class NewtonHessian {
  Exact,      // the Hessian of the energy (shifted where it is not positive definite, energy)
  Projected,  // each element's Hessian projected onto PSD matrices (ElementProjection.h)
  Hybrid,     // projected until |grad E| <= hybridSwitch |grad E(X0)|, exact from then on
  Fallback,   // exact where it is positive definite, projected (instead of shifted) where not
};
SUTURA_ENUM_WORDS(NewtonHessian, {NewtonHessian::Exact, "exact"}, {NewtonHessian::Projected, "projected"},
                  {NewtonHessian::Hybrid, "hybrid"}, {NewtonHessian::Fallback, "fallback"})
inline const char* toString(NewtonHessian h) { return enumWord(h); }

struct KinsolOptions {
  KinsolStrategy strategy = KinsolStrategy::LineSearch;
  LinearSolverKind linearSolver = LinearSolverKind::Cholmod;
  // residualTolerance -> KINSetFuncNormTol (scaling 1: max-norm of grad E, N);
  // stepTolerance -> KINSetScaledStepTol (scaling 1: max-norm of the step, m);
  // maxIterations -> KINSetNumMaxIters.
  StoppingCriteria stop;
  // Nonlinear iterations between Hessian refreshes (KINSetMaxSetupCalls). 1 = full Newton;
  // KINSOL's own default would be 10 (modified Newton).
  int maxSetupCalls = 1;
  // Anderson acceleration depth (KINSetMAA) for Picard and FixedPoint; 0 = none. 10: on
  // the tests' grid problems depth 5 needs 3x the iterations of depth 10 (memory n x depth).
  int andersonDepth = 10;
  // Newton systems by CG preconditioned with the factorisation of an earlier Hessian,
  // refactorising only when CG needs more than maxKrylovIterations (NewtonStepSolver.h).
  // CG's tolerance follows the residual for energy and none (NewtonStepSolver.h), and is
  // 1e-10 for linesearch and Picard, where KINSOL assumes exact solves.
  bool reuseFactorization = true;
  int maxKrylovIterations = 40;
  // Newton matrix; projectedTerms: labels of the energy terms whose element Hessians are
  // projected (EnergyTerm::label(): "SkinMembrane", "NeoHookean", ...; empty: all terms).
  NewtonHessian hessian = NewtonHessian::Exact;
  std::vector<std::string> projectedTerms;
  double hybridSwitch = 1e-3;
  // Energy strategy: a trial step's smallest det F must be at least this fraction of the
  // current iterate's (EnergyLineSearch.h); 0: any positive det F.
  double detFFraction = 0.5;
  // Load stepping: solve at load scales 1/n, ..., 1 when the problem has a load scale
  // (LoadScaling); 1 = one solve at full load.
  int loadSteps = 1;
  // Local relaxation (LocalRelaxation.h) with trustregion, after a step the region cut, and with
  // energy (maxSetupCalls 1), after a step that leaves the residual concentrated; residualFraction
  // 0: none.
  LocalRelaxationOptions relaxation{0.0};
};

// The Newton step solver's options for these solver options and this problem (the linear
// solver, shifts, inexact CG, systems-AMG components of a reduced system).
NewtonStepOptions newtonStepOptions(const KinsolOptions& o, MinimizationProblem& p);

class KinsolNewtonMinimizer : public Minimizer {
 public:
  explicit KinsolNewtonMinimizer(KinsolOptions options = {});
  SolveReport minimize(MinimizationProblem& problem, Vector& X, const IterationObserver& observe) override;
  const KinsolOptions& options() const { return options_; }

 private:
  SolveReport minimizeOnce(MinimizationProblem& problem, Vector& X, const IterationObserver& observe);
  KinsolOptions options_;
};

}  // namespace sutura
