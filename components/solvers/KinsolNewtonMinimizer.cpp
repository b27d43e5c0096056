#include "components/solvers/KinsolNewtonMinimizer.h"

#include "components/solvers/LoadStepping.h"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <algorithm>
#include <cstdlib>

namespace sutura {

const char* toString(KinsolStrategy s) {
  switch (s) {
    case KinsolStrategy::LineSearch: return "linesearch";
    case KinsolStrategy::None: return "none";
    case KinsolStrategy::Energy: return "energy";
    case KinsolStrategy::Picard: return "picard";
    case KinsolStrategy::FixedPoint: return "fixedpoint";
  }
  return "?";
}

namespace {

// Everything one KINSOL solve needs; KINSOL's user_data.
struct KinsolRun {
  KinsolRun(MinimizationProblem& p, const KinsolOptions& o, const IterationObserver& obs)
      : problem(p), options(o), observe(obs), linear(o.linearSolver) {}
  TimedProblem problem;
  const KinsolOptions& options;
  const IterationObserver& observe;
  SparseDirectSolver linear;
  SparseMatrix H;              // the custom SUNMatrix's content
  Vector D;                    // fixed-point diagonal scaling (N/m)
  Vector x, g, solveIn, solveOut;
  // Last feasible evaluation: KINSOL's accepted iterate is the last one it evaluated.
  Vector lastX, lastG;
  double lastE = 0;
  bool haveLast = false;
  void* mem = nullptr;
  long recorded = 0;           // iterations recorded so far
  long funcCalls = 0;
  Vector previousX;            // iterate of the last record
  bool earlyConverged = false; // fixed point / Picard: stopped by us once the residual test held
  Vector earlySolution;
  double linearSeconds = 0;
  long setups = 0;
  int refusedTrials = 0;        // energy strategy: trials refused in the current iteration
  long energyBacktracks = 0;    // energy strategy: steps halved for lack of energy decrease
  long shiftedSetups = 0;       // energy strategy: factorisations of a shifted Hessian
  double largestShift = 0;      // energy strategy: largest tau used
  double lastShift = 0;         // energy strategy: tau of the last shifted factorisation
  std::string fallbackNote, lastKinsolError, linearError;
  Stopwatch clock;
  SolveReport* report = nullptr;

  bool usesNewtonRecording() const {
    return options.strategy == KinsolStrategy::LineSearch || options.strategy == KinsolStrategy::None ||
           options.strategy == KinsolStrategy::Energy;
  }
  void record(long iteration, const Vector& X, double E, const Vector& G) {
    IterationRecord r;
    r.iteration = int(iteration);
    r.energy = E;
    r.residualNorm = maxNorm(G);
    r.stepNorm = maxNorm(X - previousX);
    r.minJacobian = problem.minJacobian(X);
    r.elapsedSeconds = clock.seconds();
    previousX = X;
    recorded = iteration;
    report->history.push_back(r);
    if (observe) observe(r);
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
  const bool feasible = r.problem.valueAndGradient(r.x, E, r.g);
  if (r.options.strategy == KinsolStrategy::Energy && r.haveLast) {
    // Full Newton (KIN_NONE): every successful call is the next iterate, so the last one is
    // the current iterate. Refuse a trial without sufficient energy decrease (while
    // KINSOL still has attempts left) as a recoverable error: KINSOL halves the step.
    if (!feasible) {
      ++r.refusedTrials;
      return 1;
    }
    const double slope = r.lastG.dot(r.x - r.lastX);
    const double slack = 1e-12 * std::abs(r.lastE);
    if (slope < 0 && E > r.lastE + 1e-4 * slope + slack && r.refusedTrials < 4) {
      ++r.refusedTrials;
      ++r.energyBacktracks;
      return 1;
    }
    r.refusedTrials = 0;
  } else if (!feasible) {
    return 1;
  }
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
      r.earlyConverged = true;   // KINSOL's own test is on the Anderson-mixed update; ours on grad E
      r.earlySolution = r.x;
      return -1;
    }
  }
  return 0;
}

int jacobianFunction(N_Vector u, N_Vector, SUNMatrix, void* data, N_Vector, N_Vector) {
  KinsolRun& r = *static_cast<KinsolRun*>(data);
  r.x = view(u);
  r.noteProgress(&r.x);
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
// Energy strategy: a Hessian that is not positive definite gets a growing diagonal shift
// H + tau diag|H| (tau = 1e-4, 1e-3, ..., 1e4) until Cholesky succeeds, so that the step is
// a descent direction of the energy (a Levenberg-Marquardt-like modified Newton step);
// an indefinite Hessian's Newton step can point uphill or far into inverted elements.
bool factorizeShifted(KinsolRun& r) {
  if (r.linear.factorize(r.H)) return true;
  if (!r.linear.notPositiveDefinite()) return false;  // singular or broken: no shift helps
  SparseMatrix shifted = r.H;
  const Vector diagonal = r.H.diagonal().cwiseAbs().cwiseMax(1e-12 * r.H.diagonal().cwiseAbs().maxCoeff());
  // Start one decade below the last shift that worked: Hessians change slowly between
  // iterations, and every failed attempt costs a factorisation.
  for (double tau = std::max(1e-4, 0.1 * r.lastShift); tau <= 1e4; tau *= 10) {
    shifted = r.H;  // same pattern: the symbolic analysis is kept
    for (int i = 0; i < shifted.rows(); ++i) shifted.coeffRef(i, i) += tau * diagonal[i];
    ++r.shiftedSetups;
    if (r.linear.factorize(shifted)) {
      r.lastShift = tau;
      r.largestShift = std::max(r.largestShift, tau);
      return true;
    }
  }
  return false;
}

int solverSetup(SUNLinearSolver S, SUNMatrix) {
  KinsolRun& r = *static_cast<KinsolRun*>(S->content);
  Stopwatch w;
  const bool shift = r.options.strategy == KinsolStrategy::Energy && r.options.linearSolver != LinearSolverKind::Klu;
  r.linear.setFallback(!shift);
  const bool ok = shift ? factorizeShifted(r) : r.linear.factorize(r.H);
  r.linearSeconds += w.seconds();
  ++r.setups;
  if (r.linear.usedFallback() && r.fallbackNote.empty())
    r.fallbackNote = std::string(toString(r.options.linearSolver)) +
                     ": Hessian not positive definite (first at nonlinear iteration " +
                     std::to_string(r.recorded) + "); factorised by KLU (LU with pivoting) instead";
  if (!ok) {
    r.linearError = r.linear.lastError();
    return SUNLS_PACKAGE_FAIL_UNREC;
  }
  return SUNLS_SUCCESS;
}
int solverSolve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  KinsolRun& r = *static_cast<KinsolRun*>(S->content);
  Stopwatch w;
  r.solveIn = view(b);
  const bool ok = r.linear.solve(r.solveIn, r.solveOut);
  if (ok) view(x) = r.solveOut;
  r.linearSeconds += w.seconds();
  if (!ok) r.linearError = "sparse solve failed (" + std::string(toString(r.options.linearSolver)) + ")";
  return ok ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_UNREC;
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
    case KinsolStrategy::LineSearch: return KIN_LINESEARCH;
    case KinsolStrategy::None: return KIN_NONE;
    case KinsolStrategy::Energy: return KIN_NONE;
    case KinsolStrategy::Picard: return KIN_PICARD;
    case KinsolStrategy::FixedPoint: return KIN_FP;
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

SolveReport KinsolNewtonMinimizer::minimize(MinimizationProblem& problem, Vector& X, const IterationObserver& observe) {
  return solveInLoadSteps(problem, X, options_.loadSteps, observe,
                          [this](MinimizationProblem& p, Vector& Y, const IterationObserver& o) { return minimizeOnce(p, Y, o); });
}

SolveReport KinsolNewtonMinimizer::minimizeOnce(MinimizationProblem& problem, Vector& X, const IterationObserver& observe) {
  SolveReport report;
  report.solver = "KinsolSolver";
  KinsolRun run(problem, options_, observe);
  run.report = &report;
  run.previousX = X;
  const StoppingCriteria& stop = options_.stop;
  const int n = int(X.size());
  auto finish = [&](bool converged, std::string message) {
    report.converged = converged;
    report.message = std::move(message);
    if (!run.fallbackNote.empty()) report.message += "; " + run.fallbackNote;
    report.iterations = int(run.recorded);
    report.seconds = run.clock.seconds();
    report.assemblySeconds = run.problem.seconds;
    report.linearSolveSeconds = run.linearSeconds;
    return report;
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

  if (options_.strategy == KinsolStrategy::FixedPoint) {
    // Gershgorin bound of the Hessian rows: D^-1 H has spectral radius <= 1, so the damped
    // gradient iteration X - D^-1 grad E is stable; Anderson acceleration speeds it up.
    SparseMatrix H0;
    if (!run.problem.hessian(X, H0)) return finish(false, "KINSOL not started: Hessian infeasible at the start");
    run.D = Vector::Zero(n);
    for (int c = 0; c < H0.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(H0, c); it; ++it) run.D[it.row()] += std::abs(it.value());
    const double floor = 1e-12 * std::max(run.D.maxCoeff(), 1e-300);
    run.D = run.D.cwiseMax(floor);
  }

  SundialsObjects s;
  if (SUNContext_Create(nullptr, &s.ctx) != 0) return finish(false, "SUNContext_Create failed");
  s.u = N_VNew_Serial(n, s.ctx);
  s.uscale = N_VNew_Serial(n, s.ctx);
  s.fscale = N_VNew_Serial(n, s.ctx);
  view(s.u) = X;
  N_VConst(1.0, s.uscale);
  if (options_.strategy == KinsolStrategy::FixedPoint)
    view(s.fscale) = run.D;  // |D (X - G(X))|_inf = |grad E|_inf: KINSOL's test in N too
  else
    N_VConst(1.0, s.fscale);
  s.mem = KINCreate(s.ctx);
  run.mem = s.mem;
  const bool accelerated = options_.strategy == KinsolStrategy::Picard || options_.strategy == KinsolStrategy::FixedPoint;
  if (accelerated && options_.andersonDepth > 0) KINSetMAA(s.mem, std::min<long>(options_.andersonDepth, n));
  int flag = KINInit(s.mem, systemFunction, s.u);
  if (flag != KIN_SUCCESS) return finish(false, "KINInit failed: " + flagName(flag));
  KINSetUserData(s.mem, &run);
  KINSetErrHandlerFn(s.mem, errorHandler, &run);
  KINSetFuncNormTol(s.mem, stop.residualTolerance);
  KINSetScaledStepTol(s.mem, stop.stepTolerance);
  KINSetNumMaxIters(s.mem, stop.maxIterations);
  KINSetMaxSetupCalls(s.mem, std::max(1, options_.maxSetupCalls));
  // KINSOL's default largest Newton step is 1000 |X0|_2 but at least 1: from X0 = 0 that
  // would cut a step of 1.5 m. Lengths are in m here: 1000 x max(|X0|_2, 1 m).
  KINSetMaxNewtonStep(s.mem, 1000.0 * std::max(X.norm(), 1.0));
  if (accelerated) KINSetReturnNewest(s.mem, SUNTRUE);
  if (options_.strategy != KinsolStrategy::FixedPoint) {
    s.A = makeMatrix(s.ctx, &run.H);
    s.LS = makeSolver(s.ctx, &run);
    flag = KINSetLinearSolver(s.mem, s.LS, s.A);
    if (flag != 0) return finish(false, "KINSetLinearSolver failed: " + std::to_string(flag));
    KINSetJacFn(s.mem, jacobianFunction);
  }

  flag = KINSol(s.mem, s.u, kinsolStrategy(options_.strategy), s.uscale, s.fscale);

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
  std::string how = run.earlyConverged ? std::string("residual test met") : flagName(flag);
  std::string msg = (converged ? "converged (" : "not converged (") + how + ") after " + std::to_string(run.recorded) +
                    " iterations: residual " + sci(report.residualNorm) + " N (tolerance " +
                    sci(stop.residualTolerance) + " N), strategy " + toString(options_.strategy);
  if (options_.strategy != KinsolStrategy::FixedPoint) msg += ", linear solver " + std::string(toString(options_.linearSolver));
  if (options_.strategy == KinsolStrategy::Energy) {
    msg += ", " + std::to_string(run.energyBacktracks) + " energy backtracks";
    if (run.largestShift > 0)
      msg += ", Hessian not positive definite: shifted by up to " + sci(run.largestShift) + " diag|H| (" +
             std::to_string(run.shiftedSetups) + " shifted factorisations)";
  }
  if (!converged && flag == KIN_STEP_LT_STPTOL) msg += "; stalled: step below stepTolerance " + sci(stop.stepTolerance) + " m";
  if (!converged && !run.linearError.empty()) msg += "; " + run.linearError;
  if (!converged && !run.lastKinsolError.empty()) msg += "; KINSOL said: " + run.lastKinsolError;
  if (!converged) msg += lastResiduals(report);
  return finish(converged, msg);
}

}  // namespace sutura
