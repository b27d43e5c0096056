#pragma once
// Trust-region Newton on the energy (KinsolSolver strategy="trustregion"; KINSOL itself is not
// used). Each iteration takes the Hessian H of the iterate X and the step p of Steihaug-Toint
// truncated CG (NewtonStepSolver::solveInTrustRegion): the model
//     m(p) = grad E . p + 1/2 p.H p,   |p|_M <= radius,
// M the (shifted until positive definite) factor or AMG hierarchy of H. The trial X + p is
// taken when it is feasible and the energy falls by at least 1e-4 of the model's prediction,
// rho = (E(X) - E(X + p)) / -m(p) > 1e-4; otherwise the radius shrinks to |p|_M / 4 and the
// step is solved again on the same Hessian (no new factorisation). The radius doubles after a
// step on the boundary with rho > 3/4 (Nocedal & Wright, Numerical Optimization, Alg. 4.1).
// Where H is indefinite, CG follows the first direction of non-positive curvature to the
// boundary instead of shifting H away from it, the usual cure for the crawl of a shifted
// Newton through a non-convex stretch. The first radius is unbounded: the first step is
// Newton's where H is positive definite, |M^-1 grad E|_M along a negative curvature.
// Below the round-off of E (a predicted decrease under 1e3 eps |E|) the ratio says nothing,
// and a feasible trial is taken, as the energy line search does near a minimum.
// After a step the region cuts short, and after the next ones while it pays, a few Newton
// sweeps on the block of unknowns where the residual then sits (options.relaxation,
// LocalRelaxation.h) let the next step be long again.
#include "components/solvers/KinsolNewtonMinimizer.h"

namespace sutura {

SolveReport trustRegionNewton(MinimizationProblem& problem, Vector& X, const KinsolOptions& options,
                              const IterationObserver& observe);

}  // namespace sutura
