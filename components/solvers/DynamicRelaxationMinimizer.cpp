#include "components/solvers/DynamicRelaxationMinimizer.h"

#include <algorithm>
#include <cmath>

namespace sutura {

namespace {

// Gershgorin row sums of the Hessian: M_ii = safety/4 sum_j |H_ij| bounds the spectral
// radius of M^-1 H by 4/safety, so unit time steps are stable (h w_max <= 2/sqrt(safety)).
bool gershgorinMass(TimedProblem& problem, const Vector& X, double safety, Vector& mass) {
  SparseMatrix H;
  if (!problem.hessian(X, H)) return false;
  mass = Vector::Zero(X.size());
  for (int c = 0; c < H.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(H, c); it; ++it) mass[it.row()] += std::abs(it.value());
  // An unknown without stiffness (none in a well-posed problem) still needs a finite mass.
  const double floor = 1e-12 * std::max(mass.maxCoeff(), 1e-300);
  mass = (0.25 * safety) * mass.cwiseMax(floor);
  return true;
}

}  // namespace

DynamicRelaxationMinimizer::DynamicRelaxationMinimizer(DynamicRelaxationOptions options)
    : options_(options) {}

SolveReport DynamicRelaxationMinimizer::minimize(MinimizationProblem& original, Vector& X,
                                                 const IterationObserver& observe) {
  MinimizerRun run("DynamicRelaxationSolver", original, observe);
  TimedProblem& problem = run.problem;
  IterationLog& log = run.log;
  const StoppingCriteria& stop = options_.stop;
  const bool kinetic = options_.damping == RelaxationDamping::Kinetic;
  int restarts = 0, massUpdates = 0, stepCuts = 0;

  double E = 0;
  Vector g;
  auto finish = [&](bool converged, std::string message) {
    return run.finish(converged,
                      std::move(message) + " (damping " + toString(options_.damping) + ", " +
                          std::to_string(restarts) + " kinetic restarts, " + std::to_string(massUpdates) +
                          " mass updates, " + std::to_string(stepCuts) + " steps shortened to stay feasible)",
                      E, g);
  };

  if (!problem.valueAndGradient(X, E, g)) {
    g.resize(0);
    return finish(false,
                  "dynamic relaxation not started: the starting point is infeasible (some det F <= 0)");
  }
  if (maxNorm(g) <= stop.residualTolerance)
    return finish(true, "converged at the starting point: residual " + sci(maxNorm(g)) + " N");

  Vector mass;
  if (!gershgorinMass(problem, X, options_.massSafety, mass))
    return finish(false, "dynamic relaxation not started: Hessian infeasible");
  ++massUpdates;

  const int n = int(X.size());
  const Vector start = X;
  Vector v = Vector::Zero(n), vNew(n), Xnew(n), gNew(n);
  double kineticBefore = 0;  // kinetic energy after the last accepted step, J
  double damping = 0;        // Underwood's c (per unit pseudo-time)
  int sinceMassUpdate = 0;
  bool atRest = true;

  for (int it = 1; it <= stop.maxIterations; ++it) {
    // Central differences, h = 1: v_{n+1/2} from v_{n-1/2} and the force -grad E(X_n).
    // From rest (the start, a kinetic restart) the first kick is a half step,
    // v_{1/2} = -M^-1 grad E / 2: a full one overshoots the stiff modes (x -> (1 - w^2) x).
    if (atRest)
      vNew = -0.5 * g.cwiseQuotient(mass);
    else if (kinetic)
      vNew = v - g.cwiseQuotient(mass);
    else
      vNew = ((2.0 - damping) * v - 2.0 * g.cwiseQuotient(mass)) / (2.0 + damping);

    if (kinetic && !atRest) {
      const double kineticNow = 0.5 * vNew.dot(mass.cwiseProduct(vNew));
      if (kineticNow < kineticBefore) {
        // Past the kinetic energy peak: X is the lowest energy along the path. Restart from
        // rest there (no evaluation needed: g is grad E(X)); not counted as an iteration.
        v.setZero();
        atRest = true;
        kineticBefore = 0;
        ++restarts;
        if (options_.massUpdateInterval > 0 && sinceMassUpdate >= options_.massUpdateInterval) {
          if (!gershgorinMass(problem, X, options_.massSafety, mass))
            return finish(false, "Hessian infeasible at a feasible iterate");
          ++massUpdates;
          sinceMassUpdate = 0;
        }
        --it;
        continue;
      }
    }

    // A trial point that inverts an element: shorter step (and a heavier mass from now on,
    // since the motion was too fast for the barrier), never an infeasible iterate.
    double Enew = 0;
    Xnew = X + vNew;
    bool feasible = problem.valueAndGradient(Xnew, Enew, gNew);
    int cuts = 0;
    while (!feasible && cuts < 60) {
      vNew *= 0.5;
      Xnew = X + vNew;
      feasible = problem.valueAndGradient(Xnew, Enew, gNew);
      ++cuts;
    }
    if (!feasible)
      return finish(false, "dynamic relaxation stopped at iteration " + std::to_string(it) +
                               ": no feasible step (every shortened step inverts an element)");
    if (cuts > 0) {
      mass *= 2.0;
      ++stepCuts;
    }

    if (kinetic) {
      kineticBefore = 0.5 * vNew.dot(mass.cwiseProduct(vNew));
    } else {
      // Underwood: local diagonal stiffness K_ii = d(grad E)_i / dX_i along the step, and the
      // Rayleigh quotient over the displacement from the start gives w_min^2.
      const Vector u = Xnew - start;
      double num = 0, den = 0;
      for (int i = 0; i < n; ++i) {
        den += u[i] * u[i] * mass[i];
        if (std::abs(vNew[i]) > 0) num += u[i] * u[i] * (gNew[i] - g[i]) / vNew[i];
      }
      const double omega2 = (num > 0 && den > 0) ? num / den : 0.0;
      damping = std::min(2.0 * std::sqrt(omega2), 1.9);
      if (options_.massUpdateInterval > 0 && sinceMassUpdate >= options_.massUpdateInterval) {
        if (!gershgorinMass(problem, Xnew, options_.massSafety, mass))
          return finish(false, "Hessian infeasible at a feasible iterate");
        ++massUpdates;
        sinceMassUpdate = 0;
      }
    }

    const double step = maxNorm(vNew);
    atRest = false;
    X.swap(Xnew);
    g.swap(gNew);
    v.swap(vNew);
    E = Enew;
    ++sinceMassUpdate;
    const double residual = maxNorm(g);
    log.record(it, X, E, residual, step);
    if (residual <= stop.residualTolerance)
      return finish(true, "converged after " + std::to_string(it) + " iterations: residual " + sci(residual) +
                              " N (tolerance " + sci(stop.residualTolerance) + " N)");
    if (step <= stop.stepTolerance)
      return finish(false, "not converged: stalled after " + std::to_string(it) + " iterations, step " +
                               sci(step) + " m below stepTolerance " + sci(stop.stepTolerance) +
                               " m, residual " + sci(residual) + " N (tolerance " +
                               sci(stop.residualTolerance) + " N)");
  }
  return finish(false, "not converged after " + std::to_string(stop.maxIterations) +
                           " iterations (maxIterations): residual " + sci(maxNorm(g)) + " N (tolerance " +
                           sci(stop.residualTolerance) + " N)");
}

}  // namespace sutura
