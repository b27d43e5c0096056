#include "components/solvers/KinsolNewtonMinimizer.h"

#include "components/solvers/EnergyLineSearch.h"
#include "components/solvers/LoadStepping.h"
#include "components/solvers/NewtonStepSolver.h"
#include "components/solvers/TrustRegionNewton.h"
#include "framework/mechanics/ReducedSystem.h"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace sutura {

NewtonStepOptions newtonStepOptions(const KinsolOptions& o, MinimizationProblem& p) {
  // The strategies whose own steps go downhill on an indefinite Hessian: energy shifts it,
  // trustregion bounds the step (its preconditioner is shifted until positive definite).
  const bool ownsStep = o.strategy == KinsolStrategy::Energy || o.strategy == KinsolStrategy::TrustRegion;
  NewtonStepOptions s;
  // AMG: the component of each unknown from the constraint map (systems AMG), when the
  // problem is a reduced system whose unknowns each move one component.
  s.kind = autoForStrategy(o.linearSolver, ownsStep);
  if (resolveLinearSolver(s.kind, p.size()) == LinearSolverKind::Amg)
    if (const auto* reduced = dynamic_cast<const ReducedSystem*>(&p))
      s.components = unknownComponents(reduced->map().P);
  s.shiftIndefinite = ownsStep;
  s.reuseFactorization = o.reuseFactorization;
  // KINSOL's line search and Picard assume exact linear solves; inexact steps only where
  // the step is ours (energy, trustregion) or taken as it is (none).
  s.inexact = ownsStep || o.strategy == KinsolStrategy::None;
  s.maxKrylovIterations = o.maxKrylovIterations;
  // Inexact steps need not be more exact than the stopping test: a tenth of its tolerance.
  if (s.inexact) s.absoluteTolerance = 0.1 * o.stop.residualTolerance;
  return s;
}

namespace {

// The energy strategy's local relaxation: with full Newton only (a sweep overwrites the run's
// Hessian, which modified Newton keeps for its next steps).
LocalRelaxationOptions relaxationOptions(const KinsolOptions& o) {
  LocalRelaxationOptions r = o.relaxation;
  r.detFFraction = o.detFFraction;
  if (o.strategy != KinsolStrategy::Energy || o.maxSetupCalls > 1) r.residualFraction = 0;
  return r;
}

// Everything one KINSOL solve needs; KINSOL's user_data.
struct KinsolRun {
  KinsolRun(MinimizationProblem& p, const KinsolOptions& o, const IterationObserver& obs, SolveReport& r)
      : problem(p),
        options(o),
        observe(obs),
        step(newtonStepOptions(o, p)),
        relaxation(relaxationOptions(o)),
        report(&r),
        log(problem, r, observe, clock) {}
  TimedProblem problem;
  const KinsolOptions& options;
  const IterationObserver& observe;
  NewtonStepSolver step;
  SparseMatrix H;           // the custom SUNMatrix's content
  SparseMatrix projectedH;  // hessian fallback: the projected Hessian of hessianX
  Vector hessianX;          // iterate of the last Hessian
  Vector D;                 // fixed-point diagonal scaling (N/m)
  Vector x, g, solveIn, solveOut;
  LineSearchResult lastLineSearch;
  // Energy strategy: local relaxation after a step that leaves the residual on a few unknowns.
  LocalRelaxation relaxation;
  bool relaxationPays = false;  // the last relaxation paid: relax after the next step too
  Vector trialG;                // the gradient at the line search's point
  // The line search's point, its energy and gradient: KINSOL's next evaluation is there.
  Vector evaluatedX, evaluatedG;
  double evaluatedE = 0;
  bool haveEvaluated = false;
  // Last feasible evaluation: KINSOL's accepted iterate is the last one it evaluated.
  Vector lastX, lastG;
  double lastE = 0;
  bool haveLast = false;
  void* mem = nullptr;
  long recorded = 0;  // iterations recorded so far
  long funcCalls = 0;
  Vector previousX;             // iterate of the last record
  bool earlyConverged = false;  // fixed point / Picard: stopped by us once the residual test held
  Vector earlySolution;
  long setups = 0;
  long energyBacktracks = 0;  // energy strategy: line-search trials beyond the first
  long shortenedSteps = 0;    // energy strategy: Newton steps taken with alpha < 1
  long detFLimitedSteps = 0;  // energy strategy: of which shortened by the det F fraction
  // Element Hessian projection (options.hessian): on now; assemblies with it and without.
  bool projecting = false;
  long projectedAssemblies = 0, exactAssemblies = 0;
  double firstResidual = 0;  // |grad E(X0)|_inf, for the hybrid's switch
  std::string lastKinsolError, linearError;
  Stopwatch clock;
  SolveReport* report = nullptr;
  IterationLog log;  // after problem, report and clock: it refers to them

  bool usesNewtonRecording() const {
    return options.strategy == KinsolStrategy::LineSearch || options.strategy == KinsolStrategy::None ||
           options.strategy == KinsolStrategy::Energy;
  }
  // The step is measured from the iterate of the last record.
  void record(long iteration, const Vector& X, double E, const Vector& G) {
    log.record(int(iteration), X, E, maxNorm(G), maxNorm(X - previousX));
    previousX = X;
    recorded = iteration;
  }
  // Newton strategies. KINSOL counts an iteration when it starts it, so a call made during
  // iteration k follows k - 1 completed iterations. The Jacobian is evaluated at the iterate
  // itself (`current`); a residual call only has the last evaluation, which is the accepted
  // point of the previous iteration (modified Newton, maxSetupCalls > 1).
  void noteProgress(const Vector* current) {
    if (!usesNewtonRecording()) return;
    long nni = 0;
    KINGetNumNonlinSolvIters(mem, &nni);
    const long completed = nni - 1;
    if (completed <= recorded) return;
    if (current && !(haveLast && lastX == *current)) {
      double E = 0;
      Vector G;
      if (problem.valueAndGradient(*current, E, G)) record(completed, *current, E, G);
      return;
    }
    if (haveLast) record(completed, lastX, lastE, lastG);
  }
};

Eigen::Map<Vector> view(N_Vector v) { return Eigen::Map<Vector>(N_VGetArrayPointer(v), N_VGetLength(v)); }

// KINSOL system function: grad E (Newton, Picard) or X - D^-1 grad E (fixed point).
// Infeasible X (det F <= 0 somewhere): recoverable error 1, KINSOL shortens the step.
int systemFunction(N_Vector u, N_Vector f, void* data) {
  KinsolRun& r = *static_cast<KinsolRun*>(data);
  r.noteProgress(nullptr);
  r.x = view(u);
  double E = 0;
  bool feasible = true;
  if (r.haveEvaluated && r.x == r.evaluatedX) {  // the energy line search's point, evaluated there
    E = r.evaluatedE;
    r.g.swap(r.evaluatedG);
  } else {
    feasible = r.problem.valueAndGradient(r.x, E, r.g);
  }
  r.haveEvaluated = false;
  // Infeasible: recoverable, KINSOL halves the step (the energy strategy's line search has
  // already checked its step, so it never gets here).
  if (!feasible) return 1;
  r.lastX = r.x;
  r.lastG = r.g;
  r.lastE = E;
  r.haveLast = true;
  if (r.options.strategy == KinsolStrategy::FixedPoint)
    view(f) = r.x - r.g.cwiseQuotient(r.D);
  else
    view(f) = r.g;
  if (!r.usesNewtonRecording()) {
    // One evaluation per iteration: call k is iterate k (call 0 is the starting point).
    const long k = r.funcCalls++;
    if (k > 0) r.record(k, r.x, E, r.g);
    if (k > 0 && maxNorm(r.g) <= r.options.stop.residualTolerance) {
      r.earlyConverged = true;  // KINSOL's own test is on the Anderson-mixed update; ours on grad E
      r.earlySolution = r.x;
      return -1;
    }
  }
  return 0;
}

// Hybrid: the exact Hessian from the first iterate whose residual has fallen by
// hybridSwitch (the last feasible evaluation is the current iterate: KIN_NONE, full Newton).
void chooseHessian(KinsolRun& r) {
  if (r.projecting && r.options.hessian == NewtonHessian::Hybrid && r.haveLast && r.lastX == r.x &&
      maxNorm(r.lastG) <= r.options.hybridSwitch * r.firstResidual) {
    r.problem.setHessianProjection(false, {});
    r.projecting = false;
  }
  ++(r.projecting ? r.projectedAssemblies : r.exactAssemblies);
}

int jacobianFunction(N_Vector u, N_Vector, SUNMatrix, void* data, N_Vector, N_Vector) {
  KinsolRun& r = *static_cast<KinsolRun*>(data);
  r.x = view(u);
  r.hessianX = r.x;
  r.noteProgress(&r.x);
  chooseHessian(r);
  return r.problem.hessian(r.x, r.H) ? 0 : 1;
}

// --- custom SUNMatrix: holds a pointer to the run's Eigen matrix ---------------------------
SUNMatrix_ID matrixId(SUNMatrix) { return SUNMATRIX_CUSTOM; }
int matrixZero(SUNMatrix A) {
  auto* H = static_cast<SparseMatrix*>(A->content);
  if (H->nonZeros()) std::fill(H->valuePtr(), H->valuePtr() + H->nonZeros(), 0.0);
  return 0;
}
void matrixDestroy(SUNMatrix A) { SUNMatFreeEmpty(A); }  // content belongs to the run

SUNMatrix makeMatrix(SUNContext ctx, SparseMatrix* H) {
  SUNMatrix A = SUNMatNewEmpty(ctx);
  A->content = H;
  A->ops->getid = matrixId;
  A->ops->zero = matrixZero;
  A->ops->destroy = matrixDestroy;
  return A;
}

// --- custom direct SUNLinearSolver: CHOLMOD / KLU through SparseDirectSolver ---------------
SUNLinearSolver_Type solverType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID solverId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int solverInitialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
// Setup: the Hessian of the new iterate (factorised now, or later if a reused factorisation
// is allowed). Solve: the Newton step; with the energy strategy, scaled by the energy line
// search from the current iterate, so that KINSOL's full step (KIN_NONE) is the line
// search's point.
int solverSetup(SUNLinearSolver S, SUNMatrix) {
  KinsolRun& r = *static_cast<KinsolRun*>(S->content);
  ++r.setups;
  r.step.setIteration(r.recorded);
  if (!r.step.setHessian(r.H)) {
    r.linearError = r.step.lastError();
    return SUNLS_PACKAGE_FAIL_UNREC;
  }
  return SUNLS_SUCCESS;
}
// Energy strategy: local relaxation (LocalRelaxation.h) from the line search's point when its
// residual is concentrated on a few unknowns, and after the steps that follow while the last
// relaxation paid. The step becomes the relaxed point's; either way the point, its energy and
// gradient are kept for KINSOL's evaluation of it.
void relaxAfterStep(KinsolRun& r) {
  Vector X = r.lastX + r.solveOut;  // bitwise the line search's point: solveOut is alpha p
  double E = r.lastLineSearch.energy;
  if (r.relaxationPays || r.relaxation.concentrated(r.trialG)) {
    const int sweeps = r.relaxation.relax(r.problem, X, E, r.trialG, r.options.stop.residualTolerance, r.H);
    r.relaxationPays =
        sweeps > 0 && r.lastLineSearch.energy - E >= kRelaxationPays * (r.lastE - r.lastLineSearch.energy);
    if (sweeps > 0) {  // KINSOL takes lastX + solveOut, the relaxed point to round-off: evaluated afresh
      r.solveOut = X - r.lastX;
      return;
    }
  }
  r.evaluatedX.swap(X);
  r.evaluatedG.swap(r.trialG);
  r.evaluatedE = E;
  r.haveEvaluated = true;
}

int solverSolve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  KinsolRun& r = *static_cast<KinsolRun*>(S->content);
  r.solveIn = view(b);
  if (!r.step.solve(r.solveIn, r.solveOut)) {
    r.linearError = r.step.lastError();
    return SUNLS_PACKAGE_FAIL_UNREC;
  }
  if (r.options.strategy == KinsolStrategy::Energy) {
    // KIN_NONE with maxSetupCalls 1: the last feasible evaluation is the current iterate.
    // Trials with their gradient when relaxing: it says whether to relax, and KINSOL's
    // evaluation of the accepted point is then this one.
    Vector* trialGradient = r.relaxation.enabled() ? &r.trialG : nullptr;
    r.lastLineSearch =
        backtrackOnEnergy(r.problem, r.lastX, r.lastE, r.lastG, r.solveOut, r.options.detFFraction, 1e-10,
                          std::numeric_limits<double>::quiet_NaN(), trialGradient);
    if (!r.lastLineSearch.accepted) {
      r.linearError = "energy line search: " + r.lastLineSearch.message;
      return SUNLS_PACKAGE_FAIL_UNREC;
    }
    r.energyBacktracks += r.lastLineSearch.trials - 1;
    if (r.lastLineSearch.alpha < 1) ++r.shortenedSteps;
    if (r.lastLineSearch.belowDetF > 0) ++r.detFLimitedSteps;
    r.solveOut *= r.lastLineSearch.alpha;
    if (r.relaxation.enabled()) relaxAfterStep(r);
  }
  view(x) = r.solveOut;
  return SUNLS_SUCCESS;
}
int solverFree(SUNLinearSolver S) {
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

SUNLinearSolver makeSolver(SUNContext ctx, KinsolRun* run) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  S->content = run;
  S->ops->gettype = solverType;
  S->ops->getid = solverId;
  S->ops->initialize = solverInitialize;
  S->ops->setup = solverSetup;
  S->ops->solve = solverSolve;
  S->ops->free = solverFree;
  return S;
}

void errorHandler(int, const char* module, const char* function, char* msg, void* data) {
  auto& r = *static_cast<KinsolRun*>(data);
  r.lastKinsolError = std::string(module) + "/" + function + ": " + msg;
}

std::string flagName(int flag) {
  char* s = KINGetReturnFlagName(flag);
  std::string name = s ? s : std::to_string(flag);
  std::free(s);
  return name;
}

int kinsolStrategy(KinsolStrategy s) {
  switch (s) {
    case KinsolStrategy::LineSearch:
      return KIN_LINESEARCH;
    case KinsolStrategy::None:
      return KIN_NONE;
    case KinsolStrategy::Energy:
      return KIN_NONE;
    case KinsolStrategy::Picard:
      return KIN_PICARD;
    case KinsolStrategy::FixedPoint:
      return KIN_FP;
    case KinsolStrategy::TrustRegion:  // not a KINSOL strategy (TrustRegionNewton.h)
      break;
  }
  return KIN_LINESEARCH;
}

// Owns the SUNDIALS objects of one solve.
struct SundialsObjects {
  SUNContext ctx = nullptr;
  N_Vector u = nullptr, uscale = nullptr, fscale = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  ~SundialsObjects() {
    if (mem) KINFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    for (N_Vector v : {u, uscale, fscale})
      if (v) N_VDestroy(v);
    if (ctx) SUNContext_Free(&ctx);
  }
};

}  // namespace

KinsolNewtonMinimizer::KinsolNewtonMinimizer(KinsolOptions options) : options_(options) {}

SolveReport KinsolNewtonMinimizer::minimize(MinimizationProblem& problem, Vector& X,
                                            const IterationObserver& observe) {
  return solveInLoadSteps(problem, X, options_.loadSteps, observe,
                          [this](MinimizationProblem& p, Vector& Y, const IterationObserver& o) {
                            return minimizeOnce(p, Y, o);
                          });
}

namespace {

// The report of a solve ending now, with the Newton step solver's statistics.
SolveReport finishReport(KinsolRun& run, SolveReport& report, bool converged, std::string message) {
  report.converged = converged;
  report.message = std::move(message);
  if (!run.step.fallbackNote().empty()) report.message += "; " + run.step.fallbackNote();
  report.iterations = int(run.recorded);
  report.seconds = run.clock.seconds();
  report.assemblySeconds = run.problem.seconds;
  report.localSweeps = run.relaxation.statistics().sweeps;
  report.localSeconds = run.relaxation.statistics().seconds;
  if (run.options.strategy != KinsolStrategy::FixedPoint) {
    reportLinearSolver(run.step.statistics(), report);
  } else {
    report.linearSolveSeconds = run.step.statistics().seconds;
    report.factorizations = run.step.statistics().factorizations;
  }
  return report;
}

// Fixed point: the Gershgorin bound of the Hessian rows, so that D^-1 H has spectral
// radius <= 1 and the damped gradient iteration X - D^-1 grad E is stable (Anderson
// acceleration speeds it up). False when the Hessian is infeasible at X.
bool setFixedPointScaling(KinsolRun& run, const Vector& X) {
  SparseMatrix H0;
  if (!run.problem.hessian(X, H0)) return false;
  run.D = Vector::Zero(X.size());
  for (int c = 0; c < H0.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(H0, c); it; ++it) run.D[it.row()] += std::abs(it.value());
  const double floor = 1e-12 * std::max(run.D.maxCoeff(), 1e-300);
  run.D = run.D.cwiseMax(floor);
  return true;
}

// Creates and configures KINSOL for the run from X; the error message, empty on success.
std::string setUpKinsol(SundialsObjects& s, KinsolRun& run, const KinsolOptions& options, const Vector& X) {
  const StoppingCriteria& stop = options.stop;
  const int n = int(X.size());
  if (SUNContext_Create(nullptr, &s.ctx) != 0) return "SUNContext_Create failed";
  s.u = N_VNew_Serial(n, s.ctx);
  s.uscale = N_VNew_Serial(n, s.ctx);
  s.fscale = N_VNew_Serial(n, s.ctx);
  view(s.u) = X;
  N_VConst(1.0, s.uscale);
  if (options.strategy == KinsolStrategy::FixedPoint)
    view(s.fscale) = run.D;  // |D (X - G(X))|_inf = |grad E|_inf: KINSOL's test in N too
  else
    N_VConst(1.0, s.fscale);
  s.mem = KINCreate(s.ctx);
  run.mem = s.mem;
  const bool accelerated =
      options.strategy == KinsolStrategy::Picard || options.strategy == KinsolStrategy::FixedPoint;
  if (accelerated && options.andersonDepth > 0) KINSetMAA(s.mem, std::min<long>(options.andersonDepth, n));
  const int flag = KINInit(s.mem, systemFunction, s.u);
  if (flag != KIN_SUCCESS) return "KINInit failed: " + flagName(flag);
  KINSetUserData(s.mem, &run);
  KINSetErrHandlerFn(s.mem, errorHandler, &run);
  KINSetFuncNormTol(s.mem, stop.residualTolerance);
  KINSetScaledStepTol(s.mem, stop.stepTolerance);
  KINSetNumMaxIters(s.mem, stop.maxIterations);
  KINSetMaxSetupCalls(s.mem, std::max(1, options.maxSetupCalls));
  // KINSOL's default largest Newton step is 1000 |X0|_2 but at least 1: from X0 = 0 that
  // would cut a step of 1.5 m. Lengths are in m here: 1000 x max(|X0|_2, 1 m).
  KINSetMaxNewtonStep(s.mem, 1000.0 * std::max(X.norm(), 1.0));
  if (accelerated) KINSetReturnNewest(s.mem, SUNTRUE);
  if (options.strategy != KinsolStrategy::FixedPoint) {
    s.A = makeMatrix(s.ctx, &run.H);
    s.LS = makeSolver(s.ctx, &run);
    const int lsFlag = KINSetLinearSolver(s.mem, s.LS, s.A);
    if (lsFlag != 0) return "KINSetLinearSolver failed: " + std::to_string(lsFlag);
    KINSetJacFn(s.mem, jacobianFunction);
  }
  return {};
}

std::string twoDecimals(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}

// The message of a finished KINSOL solve: how it ended and what the strategy did.
std::string endingMessage(const KinsolRun& run, const KinsolOptions& options, const SolveReport& report,
                          int flag, bool converged) {
  const StoppingCriteria& stop = options.stop;
  std::string how = run.earlyConverged ? std::string("residual test met") : flagName(flag);
  std::string msg = (converged ? "converged (" : "not converged (") + how + ") after " +
                    std::to_string(run.recorded) + " iterations: residual " + sci(report.residualNorm) +
                    " N (tolerance " + sci(stop.residualTolerance) + " N), strategy " +
                    toString(options.strategy);
  const NewtonStepStatistics& st = run.step.statistics();
  if (options.strategy != KinsolStrategy::FixedPoint) {
    msg += ", linear solver " + std::string(toString(options.linearSolver));
    if (options.linearSolver != st.kind) msg += std::string(" (") + toString(st.kind) + ")";
  }
  if (options.strategy != KinsolStrategy::FixedPoint && st.kind == LinearSolverKind::Amg) {
    msg += ", " + std::to_string(st.amgSetups) + " AMG setups (" + std::to_string(st.amgLevels) +
           " levels, operator complexity " + twoDecimals(st.amgOperatorComplexity) + ", " +
           (run.step.amgComponents() ? "3 components" : "scalar") + "), " +
           std::to_string(st.krylovIterations) + " CG iterations";
  } else if (options.strategy != KinsolStrategy::FixedPoint) {
    msg += ", " + std::to_string(st.factorizations) + " factorisations";
    if (options.reuseFactorization)
      msg += ", " + std::to_string(st.krylovSolves) + " steps by CG on a reused factorisation (" +
             std::to_string(st.krylovIterations) + " CG iterations)";
  }
  if (options.hessian == NewtonHessian::Fallback)
    msg += ", Hessian fallback: " + std::to_string(st.fallbacks) + " of " +
           std::to_string(run.exactAssemblies) +
           " Hessians not positive definite replaced by the projected one";
  else if (run.projectedAssemblies > 0)
    msg += ", Hessian " + std::string(toString(options.hessian)) + ": " +
           std::to_string(run.projectedAssemblies) + " of " +
           std::to_string(run.projectedAssemblies + run.exactAssemblies) +
           " assemblies with element Hessians projected onto PSD matrices";
  if (options.strategy == KinsolStrategy::Energy) {
    msg +=
        ", " + std::to_string(run.shortenedSteps) + " steps shortened (" +
        std::to_string(run.energyBacktracks) + " energy backtracks" +
        (run.detFLimitedSteps ? ", " + std::to_string(run.detFLimitedSteps) + " of them to keep det F" : "") +
        ")";
    if (st.largestShift > 0)
      msg += ", Hessian not positive definite: shifted by up to " + sci(st.largestShift) + " diag|H| (" +
             std::to_string(st.shiftedFactorizations) +
             (st.kind == LinearSolverKind::Amg ? " shifted AMG setups)" : " shifted factorisations)");
    if (run.relaxation.enabled()) msg += ", " + run.relaxation.summary();
  }
  if (!converged && flag == KIN_STEP_LT_STPTOL)
    msg += "; stalled: step below stepTolerance " + sci(stop.stepTolerance) + " m";
  if (!converged && !run.linearError.empty()) msg += "; " + run.linearError;
  if (!converged && !run.lastKinsolError.empty()) msg += "; KINSOL said: " + run.lastKinsolError;
  if (!converged) msg += lastResiduals(report);
  return msg;
}

}  // namespace

SolveReport KinsolNewtonMinimizer::minimizeOnce(MinimizationProblem& problem, Vector& X,
                                                const IterationObserver& observe) {
  if (options_.strategy == KinsolStrategy::TrustRegion)
    return trustRegionNewton(problem, X, options_, observe);
  SolveReport report;
  report.solver = "KinsolSolver";
  KinsolRun run(problem, options_, observe, report);
  run.previousX = X;
  const StoppingCriteria& stop = options_.stop;
  auto finish = [&](bool converged, std::string message) {
    return finishReport(run, report, converged, std::move(message));
  };

  // Starting point: must be feasible; already converged needs no KINSOL.
  Vector g;
  double E = 0;
  if (!run.problem.valueAndGradient(X, E, g))
    return finish(false, "KINSOL not started: the starting point is infeasible (some det F <= 0)");
  report.energy = E;
  report.residualNorm = maxNorm(g);
  if (report.residualNorm <= stop.residualTolerance)
    return finish(true, "converged at the starting point: residual " + sci(report.residualNorm) + " N");
  if (options_.strategy == KinsolStrategy::FixedPoint && !setFixedPointScaling(run, X))
    return finish(false, "KINSOL not started: Hessian infeasible at the start");

  // Element Hessian projection, on for this solve only (the problem is left exact).
  struct ProjectionGuard {
    TimedProblem& problem;
    ~ProjectionGuard() { problem.setHessianProjection(false, {}); }
  } guard{run.problem};
  run.firstResidual = report.residualNorm;
  const bool newtonMatrix = options_.strategy != KinsolStrategy::FixedPoint;
  if (newtonMatrix &&
      (options_.hessian == NewtonHessian::Projected || options_.hessian == NewtonHessian::Hybrid))
    run.projecting = run.problem.setHessianProjection(true, options_.projectedTerms);
  if (newtonMatrix && options_.hessian == NewtonHessian::Fallback &&
      run.problem.setHessianProjection(false, {}))  // the problem can project
    run.step.setIndefiniteFallback([&run]() -> const SparseMatrix* {
      run.problem.setHessianProjection(true, run.options.projectedTerms);
      const bool ok = run.problem.hessian(run.hessianX, run.projectedH);
      run.problem.setHessianProjection(false, {});
      ++run.projectedAssemblies;
      return ok ? &run.projectedH : nullptr;
    });

  SundialsObjects s;
  if (std::string error = setUpKinsol(s, run, options_, X); !error.empty()) return finish(false, error);
  const int flag = KINSol(s.mem, s.u, kinsolStrategy(options_.strategy), s.uscale, s.fscale);

  X = run.earlyConverged ? run.earlySolution : Vector(view(s.u));
  // Judge convergence on the true gradient at the returned iterate, whatever KINSOL says.
  const bool feasible = run.problem.valueAndGradient(X, E, g);
  report.energy = E;
  report.residualNorm = feasible ? maxNorm(g) : std::numeric_limits<double>::infinity();
  if (!feasible) {  // cannot happen with KINSOL's accepted iterates; never hand back a bad state silently
    return finish(false, "KINSOL returned an infeasible iterate (" + flagName(flag) + ")");
  }
  long nni = 0;
  KINGetNumNonlinSolvIters(s.mem, &nni);
  if (run.usesNewtonRecording() && nni > run.recorded) run.record(nni, X, E, g);  // the last iteration
  const bool converged = report.residualNorm <= stop.residualTolerance;
  return finish(converged, endingMessage(run, options_, report, flag, converged));
}

}  // namespace sutura
