#pragma once
// Solves the Newton system H p = b of one nonlinear iteration, given the Hessian H of the
// current iterate, in one of two ways:
//   - direct: factorise H (CHOLMOD, KLU or LDLT; the symbolic analysis is kept per
//     pattern) and solve;
//   - reused factorisation: conjugate gradients on H preconditioned by the factorisation of
//     an earlier Hessian, refactorising only when CG does not reach its tolerance within
//     `maxKrylovIterations` or meets non-positive curvature. Hessians change slowly
//     between Newton iterations, so a factor of a nearby H is a very good preconditioner,
//     and a CG iteration (one triangular solve pair and one product with H) costs a few
//     percent of a factorisation of a 3D stiffness matrix (at 57k unknowns: 0.05 s against
//     2.6 s).
// With `shiftIndefinite`, a Hessian that is not positive definite is factorised as
// H + tau diag|H| with the smallest tau in 1e-4, 1e-3, ..., 1e4 that makes Cholesky succeed,
// so that p is a descent direction (a Levenberg-Marquardt-like modified Newton step).
#include <string>

#include "components/solvers/SparseDirectSolver.h"

namespace sutura {

struct NewtonStepOptions {
  LinearSolverKind kind = LinearSolverKind::Cholmod;
  bool shiftIndefinite = false;
  bool reuseFactorization = false;
  // Reused factorisation: CG stops when |H p - b|_2 <= krylovTolerance |b|_2.
  double krylovTolerance = 1e-10;
  int maxKrylovIterations = 40;
};

struct NewtonStepStatistics {
  long factorizations = 0;         // numerical factorisations, shifted ones included
  long shiftedFactorizations = 0;  // factorisations of H + tau diag|H|
  double largestShift = 0;         // largest tau used
  long krylovSolves = 0;           // solves done by CG with a reused factorisation
  long krylovIterations = 0;       // CG iterations in all
  double seconds = 0;              // factorisations and solves, s
};

class NewtonStepSolver {
 public:
  explicit NewtonStepSolver(NewtonStepOptions options);
  // The Hessian of the new iterate. It must stay alive and unchanged until the next call
  // (solve() multiplies by it). Factorises it now unless a reused factorisation may do.
  // Returns false when it cannot be factorised; lastError() says why.
  bool setHessian(const SparseMatrix& H);
  // p with H p = b (or (H + tau diag|H|) p = b after a shifted factorisation).
  bool solve(const Vector& b, Vector& p);

  const NewtonStepStatistics& statistics() const { return stats_; }
  const std::string& lastError() const { return lastError_; }
  // Set once when a non-positive-definite Hessian was handed to KLU (no shift).
  const std::string& fallbackNote() const { return fallbackNote_; }
  void setIteration(long k) { iteration_ = k; }  // for the fallback note

 private:
  bool factorizeCurrent();
  bool factorizeShifted();
  // CG on H preconditioned by the current factor; false when it must be refactorised.
  bool preconditionedCg(const Vector& b, Vector& p);

  NewtonStepOptions options_;
  SparseDirectSolver direct_;
  const SparseMatrix* H_ = nullptr;
  bool factorIsCurrent_ = false;  // the factor is of *H_ (possibly shifted)
  bool haveFactor_ = false;
  bool refactorNext_ = false;     // the last CG was slow: refactorise at the next Hessian
  double lastShift_ = 0;
  long iteration_ = 0;
  NewtonStepStatistics stats_;
  std::string lastError_, fallbackNote_;
};

}  // namespace sutura
