// Trust-region Newton (KinsolSolver strategy="trustregion"): the Steihaug-Toint step of
// NewtonStepSolver (interior Newton step, boundary, negative curvature, the model's value),
// and the minimiser on problems with known minimisers: feasibility, monotone energy,
// indefinite Hessians, AMG.
#include <gtest/gtest.h>

#include <cmath>

#include "components/solvers/KinsolNewtonMinimizer.h"
#include "components/solvers/NewtonStepSolver.h"
#include "framework/core/SceneLoader.h"
#include "framework/mechanics/SolverComponent.h"
#include "unit/solvers/HyperelasticBlock.h"
#include "unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

KinsolOptions trustRegion(LinearSolverKind k = LinearSolverKind::Cholmod) {
  KinsolOptions o;
  o.strategy = KinsolStrategy::TrustRegion;
  o.linearSolver = k;
  o.stop.residualTolerance = 1e-9;
  return o;
}

NewtonStepOptions exactSteps() {
  NewtonStepOptions o;
  o.kind = LinearSolverKind::Cholmod;
  o.shiftIndefinite = true;
  o.inexact = false;
  o.krylovTolerance = 1e-12;
  return o;
}

double model(const SparseMatrix& H, const Vector& b, const Vector& p) {
  return -b.dot(p) + 0.5 * p.dot(H * p);
}

// H + tau diag|H|: the preconditioner whose norm bounds the step.
SparseMatrix shifted(const SparseMatrix& H, double tau) {
  SparseMatrix M = H;
  for (int i = 0; i < M.rows(); ++i) M.coeffRef(i, i) += tau * std::abs(H.coeff(i, i));
  return M;
}

TEST(SteihaugStep, InsideTheRegionItIsTheNewtonStep) {
  const SparseMatrix H = test::gridMatrix(10, 8, 1.0);
  const Vector b = test::smoothVector(H.rows(), 2.0);
  NewtonStepSolver solver(exactSteps());
  ASSERT_TRUE(solver.setHessian(H));
  Vector p;
  TrustRegionStep step;
  ASSERT_TRUE(solver.solveInTrustRegion(b, std::numeric_limits<double>::infinity(), p, step));
  EXPECT_LT((H * p - b).norm(), 1e-10 * b.norm());
  EXPECT_FALSE(step.onBoundary);
  EXPECT_FALSE(step.negativeCurvature);
  EXPECT_EQ(step.cgIterations, 1) << "M = H: the first CG iterate is the Newton step";
  EXPECT_NEAR(step.normM, std::sqrt(p.dot(H * p)), 1e-10 * step.normM);
  EXPECT_NEAR(step.modelChange, model(H, b, p), 1e-12 * std::abs(step.modelChange));
  EXPECT_NEAR(step.modelChange, -0.5 * b.dot(p), 1e-10 * std::abs(step.modelChange));
}

TEST(SteihaugStep, ASmallRegionCutsTheStepOnItsBoundaryAndTheModelStillFalls) {
  const SparseMatrix H = test::gridMatrix(10, 8, 1.0);
  const Vector b = test::smoothVector(H.rows(), 2.0);
  NewtonStepSolver solver(exactSteps());
  ASSERT_TRUE(solver.setHessian(H));
  Vector newton, p;
  TrustRegionStep full, step;
  ASSERT_TRUE(solver.solveInTrustRegion(b, std::numeric_limits<double>::infinity(), newton, full));
  const double radius = 0.3 * full.normM;
  ASSERT_TRUE(solver.solveInTrustRegion(b, radius, p, step));
  EXPECT_TRUE(step.onBoundary);
  EXPECT_NEAR(std::sqrt(p.dot(H * p)), radius, 1e-10 * radius) << "|p|_M with M = H";
  EXPECT_LT(step.modelChange, 0);
  EXPECT_GT(step.modelChange, full.modelChange) << "less decrease than the unconstrained minimum";
  EXPECT_NEAR(step.modelChange, model(H, b, p), 1e-12 * std::abs(step.modelChange));
}

TEST(SteihaugStep, AnIndefiniteHessianSendsTheStepAlongNegativeCurvatureToTheBoundary) {
  // The grid matrix with its shift -37: indefinite (its Cholesky fails).
  const SparseMatrix H = test::gridMatrix(8, 8, -37.0);
  const Vector b = test::smoothVector(H.rows(), 1.0);
  NewtonStepSolver solver(exactSteps());
  ASSERT_TRUE(solver.setHessian(H));
  ASSERT_GT(solver.shift(), 0) << "the preconditioner had to be shifted";
  const SparseMatrix M = shifted(H, solver.shift());
  for (double radius : {1e-3, 0.1, 10.0}) {
    Vector p;
    TrustRegionStep step;
    ASSERT_TRUE(solver.solveInTrustRegion(b, radius, p, step));
    EXPECT_TRUE(step.onBoundary) << radius;
    EXPECT_NEAR(std::sqrt(p.dot(M * p)), radius, 1e-9 * radius) << "|p|_M, M = H + tau diag|H|";
    EXPECT_LT(step.modelChange, 0) << radius;
    EXPECT_NEAR(step.modelChange, model(H, b, p), 1e-10 * std::abs(step.modelChange)) << radius;
    // At least the decrease of the Cauchy point (steepest descent in the M-norm to the
    // boundary or the model's minimum along it): CG's first iterate, never undone.
    Vector z = Vector::Zero(b.size());
    Eigen::SimplicialLLT<SparseMatrix> llt(M);
    z = llt.solve(b);
    const double zMz = z.dot(M * z), zHz = z.dot(H * z);
    double sigma = radius / std::sqrt(zMz);
    if (zHz > 0) sigma = std::min(sigma, b.dot(z) / zHz);
    EXPECT_LE(step.modelChange, model(H, b, sigma * z) + 1e-12 * std::abs(step.modelChange)) << radius;
  }
  Vector p;
  TrustRegionStep unbounded;
  ASSERT_TRUE(solver.solveInTrustRegion(b, std::numeric_limits<double>::infinity(), p, unbounded));
  EXPECT_TRUE(unbounded.negativeCurvature) << "no radius: stopped at the first negative curvature";
  EXPECT_TRUE(std::isfinite(unbounded.normM));
}

TEST(TrustRegionNewton, ReachesTheMinimumOfAQuadraticInOneStep) {
  test::QuadraticProblem p(test::gridMatrix(12, 9, 1.0), test::smoothVector(108, 2.0));
  Vector X = Vector::Zero(p.size());
  const SolveReport r = KinsolNewtonMinimizer(trustRegion()).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 2e-9);
  EXPECT_NE(r.message.find("strategy trustregion"), std::string::npos) << r.message;
}

TEST(TrustRegionNewton, FindsTheMinimumDownhillFromWhereTheHessianIsNegativeDefinite) {
  test::DoubleWell p;  // from 0.3..0.38, where the Hessian 3 X^2 - 1 < 0
  Vector X(5);
  X << 0.3, 0.32, 0.34, 0.36, 0.38;
  double previous = p.value(X);
  const SolveReport r = KinsolNewtonMinimizer(trustRegion()).minimize(p, X, [&](const IterationRecord& rec) {
    EXPECT_LT(rec.energy, previous);
    previous = rec.energy;
  });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - Vector::Ones(5)).lpNorm<Eigen::Infinity>(), 1e-9) << "the minimum, not the maximum at 0";
  EXPECT_EQ(r.message.find(" 0 along non-positive curvature"), std::string::npos) << r.message;
}

TEST(TrustRegionNewton, RejectsInfeasibleTrialsAndNeverRaisesTheEnergy) {
  test::LogBarrierProblem p(30, 100.0, 1e-4);  // full Newton steps from the start are infeasible
  Vector X = p.start();
  double previous = p.value(X);
  const SolveReport r = KinsolNewtonMinimizer(trustRegion()).minimize(p, X, [&](const IterationRecord& rec) {
    EXPECT_LE(rec.energy, previous);
    EXPECT_TRUE(std::isfinite(rec.energy));
    previous = rec.energy;
  });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.message.find(" 0 trial steps rejected"), std::string::npos) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(TrustRegionNewton, FollowsTheRosenbrockValleyAndKeepsElementsUninverted) {
  test::RosenbrockProblem rosenbrock(3);
  Vector X = rosenbrock.start();
  SolveReport r = KinsolNewtonMinimizer(trustRegion()).minimize(rosenbrock, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - rosenbrock.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-9);

  const double mu = 10, lambda = 40;  // compressive load: the first Newton step inverts the bar
  test::BarrierBarProblem bar(20, 0.01, mu, lambda, -3 * (2 * mu + lambda));
  X = bar.restPositions();
  double minJ = 1;
  r = KinsolNewtonMinimizer(trustRegion()).minimize(bar, X, [&](const IterationRecord& rec) {
    minJ = std::min(minJ, rec.minJacobian);
  });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_GT(minJ, 0);
  EXPECT_LT((X - bar.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(TrustRegionNewton, WithAmgEndsWhereCholmodEnds) {
  auto block = test::HyperelasticBlock::gravityLoaded(Vec3(0.1, 0.06, 0.06), {10, 6, 6});
  Vector Xc = block->start, Xa = block->start, Xe = block->start;
  const SolveReport c =
      KinsolNewtonMinimizer(trustRegion(LinearSolverKind::Cholmod)).minimize(*block->system, Xc, {});
  const SolveReport a =
      KinsolNewtonMinimizer(trustRegion(LinearSolverKind::Amg)).minimize(*block->system, Xa, {});
  KinsolOptions energy = trustRegion();
  energy.strategy = KinsolStrategy::Energy;
  const SolveReport e = KinsolNewtonMinimizer(energy).minimize(*block->system, Xe, {});
  ASSERT_TRUE(c.converged) << c.message;
  ASSERT_TRUE(a.converged) << a.message;
  ASSERT_TRUE(e.converged) << e.message;
  EXPECT_EQ(a.linearSolver, "amg");
  const double scale = std::max(1.0, Xe.lpNorm<Eigen::Infinity>());
  EXPECT_LT((Xc - Xe).lpNorm<Eigen::Infinity>(), 1e-8 * scale);
  EXPECT_LT((Xa - Xe).lpNorm<Eigen::Infinity>(), 1e-8 * scale);
}

TEST(TrustRegionNewton, NonConvergenceIsReportedWithTheLastIterate) {
  test::RosenbrockProblem p(3);
  Vector X = p.start();
  const Vector X0 = X;
  KinsolOptions o = trustRegion();
  o.stop.maxIterations = 2;
  const SolveReport r = KinsolNewtonMinimizer(o).minimize(p, X, {});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_NE(r.message.find("not converged"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("not converged (maxIterations reached) after 2 iterations"), std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("last residuals"), std::string::npos) << r.message;
  EXPECT_LT(p.value(X), p.value(X0));
}

TEST(TrustRegionNewton, KinsolSolverTakesTheWordAndRefusesTheHessianFallbackNamingTheField) {
  auto scene = loadSceneFromString(R"(<Scene><KinsolSolver strategy="trustregion"/></Scene>)", "tr.xml");
  scene->linkAndInit();
  auto* solver = scene->root().findOneComponent<SolverComponent>();
  ASSERT_NE(solver, nullptr);
  auto* k = dynamic_cast<KinsolNewtonMinimizer*>(solver->makeMinimizer().get());
  ASSERT_NE(k, nullptr);
  try {
    loadSceneFromString(R"(<Scene><KinsolSolver strategy="trustregion" hessian="fallback"/></Scene>)",
                        "tr.xml")
        ->linkAndInit();
    FAIL() << "hessian fallback accepted with trustregion";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("hessian"), std::string::npos) << what;
    EXPECT_NE(what.find("tr.xml:1"), std::string::npos) << what;
    EXPECT_NE(what.find("trustregion"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace sutura
