// <KinsolSolver>: Newton's method on grad E = 0 (KinsolNewtonMinimizer): one of SUNDIALS KINSOL's
// strategies, or a trust region (TrustRegionNewton.h).
#include <memory>
#include <sstream>

#include "components/solvers/KinsolNewtonMinimizer.h"
#include "components/solvers/StoppingFields.h"
#include "framework/core/Component.h"
#include "framework/mechanics/SolverComponent.h"

namespace sutura {

class KinsolSolver : public Component, public SolverComponent {
 public:
  Data<KinsolStrategy> strategy{
      this, "strategy", KinsolStrategy::Energy,
      "Globalisation: energy (the default: Newton steps shortened by a backtracking line search until "
      "the energy decreases enough, the Hessian shifted where it is not positive definite; the robust "
      "choice for closing a wound, where trials end next to inverting elements), trustregion "
      "(trust-region Newton on the energy; each step by "
      "Steihaug-Toint CG preconditioned with the factorisation or AMG hierarchy of the Hessian, "
      "following a direction of negative curvature to the region's boundary where the Hessian is "
      "indefinite instead of shifting it away; a trial that does not lower the energy as predicted "
      "shrinks the region; KINSOL itself is not used; the choice for a compressed membrane skin, whose Hessian is "
      "indefinite at the solution, as in the gravity stage), linesearch (KINSOL's own backtracking on "
      "|grad E|^2/2: for problems that are not minimisations; it stalls or crawls on hyperelastic "
      "ones), none (full Newton steps, shortened only to stay feasible: for comparisons), picard "
      "(X - L^-1 grad E with the Hessian L, Anderson-accelerated), fixedpoint (X - D^-1 grad E with "
      "a Gershgorin diagonal D, Anderson-accelerated; no Hessian factorisation)"};
  Data<NewtonHessian> hessian{
      this, "hessian", NewtonHessian::Exact,
      "Matrix of the Newton systems (the gradient, hence the converged answer, is always exact): "
      "exact (the energy's Hessian; with strategy energy shifted by tau diag|H| where it is not "
      "positive definite; with trustregion as it is, only its preconditioner shifted), projected (every element's Hessian, in the terms of projectedTerms, "
      "replaced by a positive semi-definite matrix equal to it where it already is: NeoHookean's "
      "stress derivative dW/dF^2 with its negative eigenvalues clamped to 0 (closed form), the other "
      "terms' nearest PSD matrix (element eigenvalues clamped to 0); no shifted factorisations, but Newton converges only linearly where a "
      "projection is active at the solution), hybrid (projected until the residual |grad E|_inf "
      "has fallen by hybridSwitch from the start of the solve, exact from then on), fallback (strategy "
      "energy only: exact where it is positive definite; where a Cholesky fails or CG meets negative "
      "curvature, the projected Hessian of the same iterate instead of a shift)"};
  Data<std::string> projectedTerms{
      this, "projectedTerms", "",
      "With hessian projected, hybrid or fallback: space-separated labels of the energy terms whose element "
      "Hessians are projected (SkinMembrane, SkinBending, NeoHookean, ChassaignacLayer); empty: every term; a label that "
      "names no term of the stage is an error"};
  Data<double> hybridSwitch{
      this, "hybridSwitch", 1e-3,
      "With hessian hybrid: the exact Hessian is used from the first iterate whose residual is at most "
      "this fraction of the starting residual (dimensionless, in (0, 1])",
      Positive() & AtMost(1.0)};
  Data<double> detFFraction{
      this, "detFFraction", 0.5,
      "With strategy energy (and in the local relaxation of trustregion): a step is shortened until the smallest det F of the trial point is at least this "
      "fraction of the current iterate's (dimensionless, in [0, 0.9]; 0: any positive det F). One step then "
      "cannot take an element most of the way to inversion, where the Newton model holds only for very "
      "short steps and the iterations that follow crawl (a fraction-to-the-boundary rule, as in "
      "interior-point methods). The converged answer does not depend on it; reaching a det F 1000 times "
      "smaller than the start's takes at least 10 steps with 0.5",
      InRange(0.0, 0.9)};
  Data<LinearSolverKind> linearSolver{
      this, "linearSolver", LinearSolverKind::Auto,
      "Linear solver of the Newton systems: cholmod (SuiteSparse Cholesky), klu "
      "(SuiteSparse LU), ldlt (Eigen SimplicialLDLT), amg (conjugate gradients preconditioned "
      "by algebraic multigrid, Hypre BoomerAMG: memory and time about linear in the unknowns, for "
      "large meshes; it needs a positive definite system, so strategy energy, which shifts "
      "indefinite Hessians, or trustregion), auto (the default: cholmod below 20000 unknowns, amg from there "
      "on with strategy energy or trustregion; cholmod with the other strategies). With a "
      "direct solver, a Hessian that is not positive definite and not shifted is factorised by "
      "KLU instead (and said so)"};
  StoppingFields stop{this, 200};
  Data<int> maxSetupCalls{
      this, "maxSetupCalls", 1,
      "Nonlinear iterations between Hessian refreshes: 1 = full Newton; KINSOL's own default is "
      "10 (modified Newton); not used by trustregion (a Hessian per iteration)",
      AtLeast(1)};
  Data<int> andersonDepth{
      this, "andersonDepth", 10,
      "Anderson acceleration depth of picard and fixedpoint (0: none); memory grows with it", NonNegative()};

  Data<bool> reuseFactorization{
      this, "reuseFactorization", true,
      "Solve each Newton system by conjugate gradients preconditioned with the factorisation "
      "of an earlier Hessian, refactorising only when CG needs more than maxKrylovIterations: "
      "far fewer factorisations on large meshes. CG stops at a relative residual of "
      "min(1e-3, |grad E| / |grad E at the start|), at least 1e-10, with trustregion, energy and none "
      "(inexact Newton: cheap steps far from the solution, exact near it), and at 1e-10 "
      "with linesearch and picard (KINSOL assumes exact solves there); false: factorise "
      "every Hessian. Not for linearSolver amg, which builds its hierarchy per Hessian "
      "(measured faster than reusing it on large meshes)"};
  Data<int> maxKrylovIterations{
      this, "maxKrylovIterations", 40,
      "With reuseFactorization and a direct linearSolver: CG iterations allowed before the Hessian is "
      "refactorised (amg allows up to 1000 per system)",
      AtLeast(1)};

  Data<int> loadSteps{
      this, "loadSteps", 1,
      "Load stepping: solve with the loads (gravity, ...) scaled to 1/n, 2/n, ..., 1, each step from "
      "the previous solution (for hard problems); 1 = one solve at full load",
      AtLeast(1)};

  Data<double> localRelaxation{
      this, "localRelaxation", 0.1,
      "Local relaxation (nonlinear elimination) with strategy trustregion, after a step the trust region cut "
      "short, and with strategy energy (full Newton, maxSetupCalls 1), after a step whose end point has its "
      "residual on a few unknowns (at most 1% of them at or above this fraction of the largest); with both, "
      "also after the following steps while the last relaxation lowered the energy by at least a tenth of "
      "its global step's decrease. A relaxation is up to localSweeps Newton steps on the unknowns whose "
      "residual is at least this fraction of the largest, with the unknowns their nodes' elements couple "
      "to, all others held (at most a tenth of the unknowns; each a small sparse Cholesky and an energy "
      "line search with the detFFraction rule); 0: none. Where a few nodes limit the step of the whole "
      "body (a compressed membrane skin, the ends of a closing wound), this lets the next global step be "
      "long again: fewer Newton iterations, each a large linear solve (dimensionless, in [0, 1]; "
      "docs/studies/speed.md, \"Local relaxation\")",
      InRange(0.0, 1.0)};
  Data<int> localSweeps{
      this, "localSweeps", 6,
      "With localRelaxation > 0: most local Newton steps after one global step (fewer when the "
      "residual test holds or a step cannot lower the energy)",
      AtLeast(1)};

  void init() override {
    if (strategy() == KinsolStrategy::TrustRegion && hessian() == NewtonHessian::Fallback)
      fail(hessian,
           "fallback replaces the shift of an indefinite Hessian, and strategy trustregion shifts none: "
           "use exact, projected or hybrid");
  }

  std::unique_ptr<Minimizer> makeMinimizer() const override {
    KinsolOptions o;
    o.loadSteps = loadSteps();
    o.strategy = strategy();
    o.linearSolver = linearSolver();
    o.hessian = hessian();
    std::istringstream labels(projectedTerms());
    for (std::string label; labels >> label;) o.projectedTerms.push_back(label);
    o.hybridSwitch = hybridSwitch();
    o.detFFraction = detFFraction();
    o.stop = stop.criteria();
    o.maxSetupCalls = maxSetupCalls();
    o.andersonDepth = andersonDepth();
    o.reuseFactorization = reuseFactorization();
    o.maxKrylovIterations = maxKrylovIterations();
    o.relaxation.residualFraction = localRelaxation();
    o.relaxation.maxSweeps = localSweeps();
    return std::make_unique<KinsolNewtonMinimizer>(o);
  }
};

SUTURA_REGISTER_COMPONENT(
    KinsolSolver, "KinsolSolver", "solver",
    "Newton's method on grad E = 0 (SUNDIALS KINSOL's strategies, or a trust region) with CHOLMOD/KLU/LDLT "
    "sparse direct solves or AMG-preconditioned CG");

}  // namespace sutura
