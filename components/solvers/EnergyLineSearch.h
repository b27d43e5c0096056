#pragma once
// Backtracking line search on the energy along a descent direction p from X: the first
// step length alpha in 1, then shrinking (quadratic interpolation of E along p, kept in
// [0.1, 0.5] of the last trial; halving where the trial is infeasible) that gives a
// feasible point (every det F > 0) with sufficient decrease
//     E(X + alpha p) <= E(X) + c1 alpha grad E . p,   c1 = 1e-4 (Armijo).
// Near a minimum the decrease falls below the round-off of E; then the first feasible trial
// is taken (Newton's step, where Newton converges quadratically).
// With detFFraction > 0 a trial is also infeasible when its smallest det F is below
// detFFraction times X's (a fraction-to-the-boundary rule, as interior-point methods keep
// iterates off the boundary of the feasible set: Nocedal and Wright, Numerical
// Optimization, 2nd ed., 2006, §19.2). One step then cannot take an element most of the
// way to inversion, where the Newton model of a hyperelastic energy holds only for very
// short steps and the iterations after such a step crawl.
#include <limits>
#include <string>

#include "components/solvers/SolverSupport.h"

namespace sutura {

struct LineSearchResult {
  bool accepted = false;
  double alpha = 0;
  double energy = 0;   // E at the accepted point
  int trials = 0;      // energy evaluations
  int infeasible = 0;  // of which infeasible (det F <= 0, or below the fraction asked)
  int belowDetF = 0;   // of which feasible but with det F below detFFraction of X's
  // Smallest det F of the accepted point, when detFFraction > 0 made it known (NaN otherwise).
  double minJacobian = std::numeric_limits<double>::quiet_NaN();
  std::string message;  // why it failed
};

// detFAtX: X's smallest det F when the caller knows it (NaN: computed here, with
// detFFraction > 0). acceptedGradient: when given, every trial is evaluated with its gradient,
// which then holds the accepted point's (one pass instead of a value and a gradient pass after
// the search, for a caller that needs both and expects the first trial to be accepted).
LineSearchResult backtrackOnEnergy(TimedProblem& problem, const Vector& X, double energy,
                                   const Vector& gradient, const Vector& p, double detFFraction = 0.0,
                                   double minAlpha = 1e-10,
                                   double detFAtX = std::numeric_limits<double>::quiet_NaN(),
                                   Vector* acceptedGradient = nullptr);

}  // namespace sutura
