#pragma once
// Load stepping (continuation) around any single solve: the problem's loads are scaled to
// 1/n, 2/n, ..., 1 (LoadScaling, MinimizationProblem.h) and each step starts from the
// previous step's solution. Hard problems (large loads, near-inversion) then take small
// steps in the path of equilibria instead of one large step from the rest shape.
#include <string>

#include "components/solvers/SolverSupport.h"

namespace sutura {

// `solveOnce(problem, X, observer)` is one minimisation at the current scale. The merged
// report numbers iterations (and their elapsed time) continuously over the steps;
// converged only when every step converged; a failing step ends the continuation.
template <class SolveOnce>
SolveReport solveInLoadSteps(MinimizationProblem& problem, Vector& X, int steps,
                             const IterationObserver& observe, SolveOnce&& solveOnce) {
  auto* scaling = dynamic_cast<LoadScaling*>(&problem);
  if (steps <= 1 || !scaling) {
    SolveReport r = solveOnce(problem, X, observe);
    if (steps > 1) r.message += "; loadSteps ignored: this problem has no load scale";
    return r;
  }
  SolveReport merged;
  for (int k = 1; k <= steps; ++k) {
    scaling->setLoadScale(double(k) / steps);
    SolveReport r = solveOnce(problem, X, [&](const IterationRecord& record) {
      IterationRecord shifted = record;
      shifted.iteration += merged.iterations;  // the steps before this one
      shifted.elapsedSeconds += merged.seconds;
      if (observe) observe(shifted);
    });
    merged.append(r);
    merged.message = "load step " + std::to_string(k) + "/" + std::to_string(steps) + ": " + r.message;
    if (!r.converged) break;
  }
  scaling->setLoadScale(1.0);
  if (merged.converged) merged.message = std::to_string(steps) + " load steps, " + merged.message;
  return merged;
}

}  // namespace sutura
