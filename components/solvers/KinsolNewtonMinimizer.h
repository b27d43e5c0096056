#pragma once
// Newton's method on grad E(X) = 0 with SUNDIALS KINSOL (6.x), sparse direct linear solves
// (CHOLMOD Cholesky, or KLU) on the assembled reduced Hessian.
#include <string>

#include "components/solvers/SolverSupport.h"
#include "components/solvers/SparseDirectSolver.h"

namespace sutura {

enum class KinsolStrategy {
  LineSearch,  // KIN_LINESEARCH: Newton + backtracking on 1/2 |grad E|^2 (default)
  None,        // KIN_NONE: full Newton steps (halved only when a trial point is infeasible)
  Picard,      // KIN_PICARD: X <- X - H0^-1 grad E(X), H0 = Hessian at the start (+ Anderson)
  FixedPoint,  // KIN_FP: X <- X - D^-1 grad E(X), D = Gershgorin diagonal of H(X0), Anderson-accelerated
};
const char* toString(KinsolStrategy s);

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
  // Anderson acceleration depth (KINSetMAA) for Picard and FixedPoint; 0 = none.
  int andersonDepth = 5;
};

class KinsolNewtonMinimizer : public Minimizer {
 public:
  explicit KinsolNewtonMinimizer(KinsolOptions options = {});
  SolveReport minimize(MinimizationProblem& problem, Vector& X, const IterationObserver& observe) override;
  const KinsolOptions& options() const { return options_; }

 private:
  KinsolOptions options_;
};

}  // namespace sutura
