#pragma once
// Backtracking line search on the energy along a descent direction p from X: the first
// step length alpha in 1, then shrinking (quadratic interpolation of E along p, kept in
// [0.1, 0.5] of the last trial; halving where the trial is infeasible) that gives a
// feasible point (every det F > 0) with sufficient decrease
//     E(X + alpha p) <= E(X) + c1 alpha grad E . p,   c1 = 1e-4 (Armijo).
// Near a minimum the decrease falls below the round-off of E; then the first feasible trial
// is taken (Newton's step, where Newton converges quadratically).
#include <string>

#include "components/solvers/SolverSupport.h"

namespace sutura {

struct LineSearchResult {
  bool accepted = false;
  double alpha = 0;
  double energy = 0;    // E at the accepted point
  int trials = 0;       // energy evaluations
  int infeasible = 0;   // of which infeasible
  std::string message;  // why it failed
};

LineSearchResult backtrackOnEnergy(TimedProblem& problem, const Vector& X, double energy,
                                   const Vector& gradient, const Vector& p, double minAlpha = 1e-10);

}  // namespace sutura
