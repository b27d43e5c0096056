#include "components/solvers/EnergyLineSearch.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sutura {

LineSearchResult backtrackOnEnergy(TimedProblem& problem, const Vector& X, double energy,
                                   const Vector& gradient, const Vector& p, double detFFraction,
                                   double minAlpha, double detFAtX, Vector* acceptedGradient) {
  constexpr double c1 = 1e-4;
  LineSearchResult result;
  const double slope = gradient.dot(p);
  if (!(slope < 0)) {
    result.message = "not a descent direction (grad E . p = " + sci(slope) + " J)";
    return result;
  }
  // What a difference of energies can resolve: below it, E(X + alpha p) - E(X) is noise.
  const double roundOff = 1e-12 * std::max(std::abs(energy), 1e-300);
  // The smallest det F a trial may have (0: any positive one).
  double lowestDetF = 0;
  if (detFFraction > 0) {
    const double here = std::isnan(detFAtX) ? problem.minJacobian(X) : detFAtX;
    if (std::isfinite(here) && here > 0) lowestDetF = detFFraction * here;
  }
  Vector trial;
  for (double alpha = 1; alpha >= minAlpha;) {
    trial = X + alpha * p;
    double E = std::numeric_limits<double>::infinity();
    if (acceptedGradient) {
      if (!problem.valueAndGradient(trial, E, *acceptedGradient)) E = std::numeric_limits<double>::infinity();
    } else {
      E = problem.value(trial);
    }
    double trialDetF = std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(E) && lowestDetF > 0 && (trialDetF = problem.minJacobian(trial)) < lowestDetF) {
      E = std::numeric_limits<double>::infinity();
      ++result.belowDetF;
    }
    ++result.trials;
    if (!std::isfinite(E)) {
      ++result.infeasible;
      alpha *= 0.5;
      continue;
    }
    if (E <= energy + c1 * alpha * slope || alpha * std::abs(slope) <= roundOff) {
      result.accepted = true;
      result.alpha = alpha;
      result.energy = E;
      result.minJacobian = trialDetF;
      return result;
    }
    // Minimiser of the quadratic through E(X), its slope and E(X + alpha p).
    const double curvature = E - energy - alpha * slope;  // > 0 here
    const double next = -slope * alpha * alpha / (2 * curvature);
    alpha = std::clamp(next, 0.1 * alpha, 0.5 * alpha);
  }
  result.message =
      "no step length >= " + sci(minAlpha) + " gives a feasible point with enough energy decrease (" +
      std::to_string(result.trials) + " trials, " + std::to_string(result.infeasible) + " infeasible" +
      (result.belowDetF ? ", " + std::to_string(result.belowDetF) + " of them by the det F fraction" : "") +
      ")";
  return result;
}

}  // namespace sutura
