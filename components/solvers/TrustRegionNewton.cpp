#include "components/solvers/TrustRegionNewton.h"

#include <cmath>
#include <limits>

namespace sutura {

namespace {

constexpr double kAcceptRatio = 1e-4, kShrinkRatio = 0.25, kExpandRatio = 0.75;
constexpr int kMaxTrialsPerHessian = 60;  // the radius shrinks 4^60-fold before it gives up

constexpr int kMaxEnlargements = 10;  // radius doublings tried on one Hessian

struct TrustRegionCounts {
  long rejected = 0, onBoundary = 0, negativeCurvature = 0, enlargements = 0;
};

// The best accepted trial on the current Hessian.
struct Candidate {
  bool valid = false;
  Vector X, g, step;
  double E = 0;
  TrustRegionStep info;
  void take(const Vector& x, double e, const Vector& gradient, const Vector& p, const TrustRegionStep& i) {
    valid = true;
    X = x;
    E = e;
    g = gradient;
    step = p;
    info = i;
  }
};

// "converged (residual test met) after ..." / "not converged (maxIterations reached) after
// ...": how the solve ended in parentheses, as KINSOL's strategies say it, then what it did.
std::string endingMessage(bool converged, const std::string& how, const std::string& detail, int iterations,
                          const SolveReport& report, const KinsolOptions& options,
                          const NewtonStepSolver& step, const TrustRegionCounts& counts,
                          const LocalRelaxation& relaxation) {
  const NewtonStepStatistics& st = step.statistics();
  std::string msg = std::string(converged ? "converged (" : "not converged (") + how + ") after " +
                    std::to_string(iterations) + " iterations: residual " + sci(report.residualNorm) +
                    " N (tolerance " + sci(options.stop.residualTolerance) +
                    " N), strategy trustregion, linear solver " + toString(options.linearSolver);
  if (options.linearSolver != st.kind) msg += std::string(" (") + toString(st.kind) + ")";
  msg += ", " + std::to_string(st.factorizations) +
         (st.kind == LinearSolverKind::Amg ? " AMG setups, " : " factorisations, ") +
         std::to_string(st.krylovIterations) + " CG iterations, " + std::to_string(counts.rejected) +
         " trial steps rejected, " + std::to_string(counts.onBoundary) +
         " steps on the trust-region boundary (" + std::to_string(counts.negativeCurvature) +
         " along non-positive curvature; " + std::to_string(counts.enlargements) +
         " radius doublings on a Hessian)";
  if (relaxation.enabled()) msg += ", " + relaxation.summary();
  if (st.largestShift > 0) msg += ", preconditioner shifted by up to " + sci(st.largestShift) + " diag|H|";
  if (!detail.empty()) msg += "; " + detail;
  if (!converged) msg += lastResiduals(report);
  return msg;
}

}  // namespace

SolveReport trustRegionNewton(MinimizationProblem& p, Vector& X, const KinsolOptions& options,
                              const IterationObserver& observe) {
  SolveReport report;
  report.solver = "KinsolSolver";
  Stopwatch clock;
  TimedProblem problem(p);
  IterationLog log(problem, report, observe, clock);
  NewtonStepSolver step(newtonStepOptions(options, p));
  const StoppingCriteria& stop = options.stop;
  TrustRegionCounts counts;
  LocalRelaxationOptions relaxationOptions = options.relaxation;
  relaxationOptions.detFFraction = options.detFFraction;
  LocalRelaxation relaxation(relaxationOptions);
  bool relaxationPays = false;  // the last relaxation lowered E enough to relax after the next step too
  int iterations = 0;
  auto finish = [&](bool converged, const std::string& how, const std::string& detail = {}) {
    report.converged = converged;
    report.iterations = iterations;
    report.seconds = clock.seconds();
    report.assemblySeconds = problem.seconds;
    reportLinearSolver(step.statistics(), report);
    report.localSweeps = relaxation.statistics().sweeps;
    report.localSeconds = relaxation.statistics().seconds;
    report.message =
        endingMessage(converged, how, detail, iterations, report, options, step, counts, relaxation);
    return report;
  };

  double E = 0;
  Vector g;
  if (!problem.valueAndGradient(X, E, g)) {
    report.residualNorm = std::numeric_limits<double>::infinity();
    return finish(false, "not started", "the starting point is infeasible (some det F <= 0)");
  }
  report.energy = E;
  report.residualNorm = maxNorm(g);
  if (options.hessian == NewtonHessian::Fallback)
    return finish(false, "not started",
                  "hessian fallback replaces a shift, and trustregion shifts no Hessian: use exact");
  // Element Hessian projection, on for this solve only (the problem is left exact).
  struct ProjectionGuard {
    TimedProblem& problem;
    ~ProjectionGuard() { problem.setHessianProjection(false, {}); }
  } guard{problem};
  bool projecting =
      (options.hessian == NewtonHessian::Projected || options.hessian == NewtonHessian::Hybrid) &&
      problem.setHessianProjection(true, options.projectedTerms);
  const double firstResidual = report.residualNorm;

  double radius = std::numeric_limits<double>::infinity();
  SparseMatrix H;
  Vector stepVector, trialX, trialG, previousX;
  const double roundoff = 1e3 * std::numeric_limits<double>::epsilon();
  while (report.residualNorm > stop.residualTolerance) {
    if (iterations >= stop.maxIterations)
      return finish(false, "maxIterations reached", "maxIterations " + std::to_string(stop.maxIterations));
    if (projecting && options.hessian == NewtonHessian::Hybrid &&
        report.residualNorm <= options.hybridSwitch * firstResidual)
      projecting = !problem.setHessianProjection(false, {});
    if (!problem.hessian(X, H))
      return finish(false, "Hessian failed", "the Hessian is not finite at the iterate");
    step.setIteration(iterations);
    if (!step.setHessian(H)) return finish(false, "linear solver failed", step.lastError());
    // Trials on this Hessian until one is accepted (each a CG solve on the same preconditioner).
    // A trial accepted on the boundary with a model this good (rho > 3/4) is not taken yet:
    // the radius doubles and the step is solved again on the same Hessian, as long as the
    // energy keeps falling with rho > 3/4 (at most kMaxEnlargements times). Without this, a
    // radius cut by one bad trial (an element close to inverting) would need one Hessian per
    // doubling to grow back.
    bool accepted = false;
    int enlargements = 0;
    Candidate best;
    for (int trial = 0; trial < kMaxTrialsPerHessian; ++trial) {
      TrustRegionStep info;
      if (!step.solveInTrustRegion(-g, radius, stepVector, info))
        return finish(false, "linear solver failed", step.lastError());
      // Stalled: the radius has shrunk below stepTolerance (an interior step that small is
      // Newton's on a stiff problem: taken, the residual test then decides).
      if (info.onBoundary && maxNorm(stepVector) <= stop.stepTolerance && !best.valid)
        return finish(false, "stalled", "step below stepTolerance " + sci(stop.stepTolerance) + " m");
      trialX = X + stepVector;
      double trialE = 0;
      const bool feasible = problem.valueAndGradient(trialX, trialE, trialG);
      const double predicted = -info.modelChange;
      // An infeasible trial (some det F <= 0) counts as a failed one (rho = -infinity).
      double rho = -std::numeric_limits<double>::infinity();
      if (feasible)
        rho =
            predicted <= roundoff * std::max(std::abs(E), std::abs(trialE)) ? 1.0 : (E - trialE) / predicted;
      if (best.valid) {  // an enlargement of an accepted trial: kept only if better still
        if (rho > kExpandRatio && trialE < best.E) {
          best.take(trialX, trialE, trialG, stepVector, info);
          if (info.onBoundary && ++enlargements < kMaxEnlargements) {
            radius = 2 * info.normM;
            continue;
          }
        } else {
          radius = best.info.normM;  // the last radius that held
        }
        accepted = true;
        break;
      }
      if (rho < kShrinkRatio)
        radius = kShrinkRatio * info.normM;
      else if (rho > kExpandRatio && info.onBoundary)
        radius = 2 * info.normM;
      else if (!std::isfinite(radius))
        radius = info.normM;
      if (!(rho > kAcceptRatio)) {
        ++counts.rejected;
        continue;
      }
      best.take(trialX, trialE, trialG, stepVector, info);
      if (rho > kExpandRatio && info.onBoundary && ++enlargements <= kMaxEnlargements) continue;
      accepted = true;
      break;
    }
    accepted = accepted || best.valid;  // the trials ran out during enlargements: the best one holds
    if (accepted) {
      const double stepFrom = E;
      previousX = X;
      counts.onBoundary += best.info.onBoundary;
      counts.negativeCurvature += best.info.negativeCurvature;
      counts.enlargements += enlargements;
      X = best.X;
      E = best.E;
      g = best.g;
      // Relax where the residual sits (LocalRelaxation.h) after a step the region cut short,
      // and after the steps that follow as long as the last relaxation paid: lowered the
      // energy by at least kRelaxationPays of what its global step did. A problem whose steps
      // all stay inside the region never pays for a sweep.
      if (best.info.onBoundary || relaxationPays) {
        const double relaxedFrom = E;
        const int sweeps = relaxation.relax(problem, X, E, g, stop.residualTolerance, H);
        relaxationPays = sweeps > 0 && relaxedFrom - E >= kRelaxationPays * (stepFrom - relaxedFrom);
      }
      ++iterations;
      report.energy = E;
      report.residualNorm = maxNorm(g);
      log.record(iterations, X, E, report.residualNorm, maxNorm(X - previousX));
    }
    if (!accepted)
      return finish(false, "stalled",
                    "no acceptable step in " + std::to_string(kMaxTrialsPerHessian) +
                        " trials on one Hessian (trust radius " + sci(radius) + ")");
  }
  return finish(true, "residual test met");
}

}  // namespace sutura
