// linearSolver amg: CG preconditioned by BoomerAMG (AmgPreconditioner) for the Newton
// systems; the components of the reduced unknowns; auto's choice; indefinite systems
// shifted (or refused) as with the direct solvers; the same answer as CHOLMOD on a scene.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>

#include <Eigen/SparseCholesky>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "components/solvers/AmgPreconditioner.h"
#include "components/solvers/KinsolNewtonMinimizer.h"
#include "components/solvers/NewtonStepSolver.h"
#include "framework/core/RunContext.h"
#include "framework/core/SceneLoader.h"
#include "framework/mechanics/SolverComponent.h"
#include "framework/stage/MechanicalState.h"
#include "unit/solvers/HyperelasticBlock.h"

namespace sutura {
namespace {

namespace fs = std::filesystem;

// A clamped soft block under gravity: the stiffness at rest is an SPD elasticity matrix.
struct Elasticity {
  std::unique_ptr<test::HyperelasticBlock> block =
      test::HyperelasticBlock::gravityLoaded(Vec3(0.12, 0.08, 0.08), {12, 8, 8});
  SparseMatrix H;
  Vector b;
  Elasticity() {
    EXPECT_TRUE(block->system->hessian(block->start, H));
    EXPECT_TRUE(block->system->gradient(block->start, b));
    b = -b;
  }
  // H - 0.3 diag(H): elasticity's smallest eigenvalues are far below its diagonal, so
  // this has negative eigenvalues.
  SparseMatrix indefinite() const {
    SparseMatrix A = H;
    for (int i = 0; i < A.rows(); ++i) A.coeffRef(i, i) -= 0.3 * H.coeff(i, i);
    return A;
  }
};

NewtonStepOptions amgOptions(const std::vector<int>& components, bool shift = false) {
  NewtonStepOptions o;
  o.kind = LinearSolverKind::Amg;
  o.inexact = false;
  o.krylovTolerance = 1e-10;
  o.components = components;
  o.shiftIndefinite = shift;
  return o;
}

TEST(AmgSolver, UnknownsOfAClampedBlockMoveOneComponentEachInNodeBlocks) {
  Elasticity e;
  bool blocks = false;
  const std::vector<int> c = unknownComponents(e.block->map.P, &blocks);
  ASSERT_EQ(int(c.size()), e.H.rows());
  EXPECT_TRUE(blocks);
  for (int j = 0; j < int(c.size()); ++j) ASSERT_EQ(c[j], j % 3) << j;
}

TEST(AmgSolver, AnUnknownMovingTwoComponentsGivesScalarAmg) {
  // Node 0 slides on the plane x = y (one unknown moves both x and y), node 1 is free.
  SparseMatrix P(6, 5);
  P.insert(0, 0) = std::sqrt(0.5);
  P.insert(1, 0) = std::sqrt(0.5);
  P.insert(2, 1) = 1;
  P.insert(3, 2) = 1;
  P.insert(4, 3) = 1;
  P.insert(5, 4) = 1;
  P.makeCompressed();
  bool blocks = true;
  EXPECT_TRUE(unknownComponents(P, &blocks).empty());
  EXPECT_FALSE(blocks);
}

TEST(AmgSolver, CgReachesItsToleranceOnElasticityWithAndWithoutComponents) {
  Elasticity e;
  for (bool systems : {true, false}) {
    NewtonStepSolver s(amgOptions(systems ? unknownComponents(e.block->map.P) : std::vector<int>{}));
    ASSERT_TRUE(s.setHessian(e.H));
    Vector p;
    ASSERT_TRUE(s.solve(e.b, p)) << s.lastError();
    EXPECT_LE((e.H * p - e.b).norm(), 1e-10 * e.b.norm()) << "systems " << systems;
    EXPECT_EQ(s.statistics().kind, LinearSolverKind::Amg);
    EXPECT_EQ(s.statistics().amgSetups, 1);
    EXPECT_GE(s.statistics().amgLevels, 2);
    EXPECT_GT(s.statistics().solverNonzeros, e.H.nonZeros());  // the finest operator and more
    EXPECT_GT(s.statistics().krylovIterations, 1);
    EXPECT_LT(s.statistics().krylovIterations, 200) << "AMG should precondition well";
    EXPECT_EQ(s.amgComponents(), systems);
  }
}

// CG needs a symmetric positive definite preconditioner: the V-cycle (forward Gauss-Seidel
// down, backward up) must be one, z = M r with r2.M r1 = r1.M r2 to round-off and r.M r > 0,
// on one thread and on two (the threads' Gauss-Seidel blocks must be swept back in reverse).
TEST(AmgSolver, VCycleIsASymmetricPositiveDefiniteOperator) {
  Elasticity e;
  std::srand(7);
  const Vector r1 = Vector::Random(e.H.rows()), r2 = Vector::Random(e.H.rows());
#ifdef _OPENMP
  const int before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
#else
  for (int threads : {1}) {
#endif
    SCOPED_TRACE(std::to_string(threads) + " thread(s)");
    for (bool systems : {true, false}) {
      AmgPreconditioner amg;
      ASSERT_TRUE(amg.setup(e.H, systems ? unknownComponents(e.block->map.P) : std::vector<int>{}))
          << amg.lastError();
      Vector z1, z2;
      ASSERT_TRUE(amg.apply(r1, z1));
      ASSERT_TRUE(amg.apply(r2, z2));
      const double scale = r1.norm() * z2.norm();
      EXPECT_LE(std::abs(r2.dot(z1) - r1.dot(z2)), 1e-12 * scale) << "systems " << systems;
      EXPECT_GT(r1.dot(z1), 0);
      EXPECT_GT(r2.dot(z2), 0);
    }
  }
#ifdef _OPENMP
  omp_set_num_threads(before);
#endif
}

TEST(AmgSolver, ReusedHierarchyServesTheNextHessian) {
  Elasticity e;
  NewtonStepOptions o = amgOptions(unknownComponents(e.block->map.P));
  o.reuseAmgHierarchy = true;
  NewtonStepSolver s(o);
  ASSERT_TRUE(s.setHessian(e.H));
  Vector p;
  ASSERT_TRUE(s.solve(e.b, p));
  // The Hessian of a nearby iterate (a tenth of the step): a new matrix, the old hierarchy.
  SparseMatrix H1;
  ASSERT_TRUE(e.block->system->hessian(e.block->start + 0.1 * p, H1));
  ASSERT_TRUE(s.setHessian(H1));
  Vector p1;
  ASSERT_TRUE(s.solve(e.b, p1)) << s.lastError();
  EXPECT_LE((H1 * p1 - e.b).norm(), 1e-10 * e.b.norm());
  EXPECT_EQ(s.statistics().amgSetups, 1);
}

TEST(AmgSolver, ByDefaultEachHessianGetsItsOwnHierarchy) {
  Elasticity e;
  NewtonStepOptions o = amgOptions(unknownComponents(e.block->map.P));
  o.reuseFactorization = true;  // the direct solvers' reuse: not the AMG's
  NewtonStepSolver s(o);
  Vector p;
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(s.setHessian(e.H));
    ASSERT_TRUE(s.solve(e.b, p));
  }
  EXPECT_EQ(s.statistics().amgSetups, 2);
}

TEST(AmgSolver, IndefiniteSystemIsShiftedOrRefusedNeverSolvedSilently) {
  Elasticity e;
  const SparseMatrix A = e.indefinite();
  const std::vector<int> c = unknownComponents(e.block->map.P);
  {
    NewtonStepSolver s(amgOptions(c, /*shift=*/true));
    ASSERT_TRUE(s.setHessian(A));
    Vector p;
    ASSERT_TRUE(s.solve(e.b, p)) << s.lastError();
    EXPECT_GT(s.shift(), 0);
    EXPECT_GT(s.statistics().shiftedFactorizations, 0);
    Vector shifted = A * p + s.shift() * A.diagonal().cwiseAbs().cwiseProduct(p);
    EXPECT_LE((shifted - e.b).norm(), 1e-9 * e.b.norm());
    EXPECT_GT(p.dot(e.b), 0) << "a descent direction of the energy";
  }
  {
    NewtonStepSolver s(amgOptions(c, /*shift=*/false));
    ASSERT_TRUE(s.setHessian(A));
    Vector p;
    EXPECT_FALSE(s.solve(e.b, p));
    EXPECT_NE(s.lastError().find("not positive definite"), std::string::npos) << s.lastError();
  }
}

// The shift ladder (decades from 1e-4) skips the rungs that the curvature CG met proves too
// small, and ends on the rung the full ladder would reach: the smallest decade that makes
// the matrix positive definite, checked here by Cholesky factorisations.
TEST(AmgSolver, ShiftLadderSkipsRungsThatCurvatureRulesOutAndEndsOnTheLaddersShift) {
  Elasticity e;
  const SparseMatrix A = e.indefinite();
  const Vector D = A.diagonal().cwiseAbs();
  auto positiveDefinite = [&](double tau) {
    SparseMatrix S = A;
    for (int i = 0; i < S.rows(); ++i) S.coeffRef(i, i) += tau * D[i];
    return Eigen::SimplicialLLT<SparseMatrix>(S).info() == Eigen::Success;
  };
  double ladder = 1e-4;
  while (!positiveDefinite(ladder)) ladder *= 10;
  ASSERT_GE(ladder, 1e-2) << "the test needs a shift several rungs up";
  int rungs = 2;  // tau = 0 and the last rung
  for (double t = 1e-4; t < ladder; t *= 10) ++rungs;

  NewtonStepSolver s(amgOptions(unknownComponents(e.block->map.P), /*shift=*/true));
  ASSERT_TRUE(s.setHessian(A));
  Vector p;
  ASSERT_TRUE(s.solve(e.b, p)) << s.lastError();
  EXPECT_DOUBLE_EQ(s.shift(), ladder);
  EXPECT_LT(s.statistics().amgSetups, rungs) << "no rung skipped";
  const Vector shifted = A * p + s.shift() * D.cwiseProduct(p);
  EXPECT_LE((shifted - e.b).norm(), 1e-9 * e.b.norm());
}

// Trust region on AMG: a V-cycle is a valid (positive definite) preconditioner only for a
// positive definite matrix. On an indefinite Hessian the hierarchy of H itself can be close
// to singular, and a step bounded in its norm could then be metres long; the shift goes up
// until CG finds no non-positive curvature of H + tau diag|H|, and the step stays that of
// a shifted Newton system's scale.
TEST(AmgSolver, TrustRegionStepsOnAnIndefiniteHessianUseAShiftedPositiveDefiniteHierarchy) {
  Elasticity e;
  const SparseMatrix A = e.indefinite();
  const std::vector<int> c = unknownComponents(e.block->map.P);
  NewtonStepOptions o = amgOptions(c, /*shift=*/true);
  NewtonStepSolver s(o);
  ASSERT_TRUE(s.setHessian(A));
  Vector p;
  TrustRegionStep step;
  ASSERT_TRUE(s.solveInTrustRegion(e.b, std::numeric_limits<double>::infinity(), p, step)) << s.lastError();
  EXPECT_GT(s.shift(), 0) << "the hierarchy of the indefinite H itself is not a preconditioner";
  EXPECT_TRUE(std::isfinite(step.normM));
  EXPECT_LT(step.modelChange, 0);
  EXPECT_NEAR(step.modelChange, -e.b.dot(p) + 0.5 * p.dot(A * p), 1e-9 * std::abs(step.modelChange));
  // Not longer than the step of the shifted system itself, (A + tau diag|A|)^-1 b, by more
  // than the radius allows: |p|_M <= |M^-1 b|_M, so within a small factor in the 2-norm.
  SparseMatrix shifted = A;
  for (int i = 0; i < A.rows(); ++i) shifted.coeffRef(i, i) += s.shift() * std::abs(A.coeff(i, i));
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(shifted);
  const Vector reference = ldlt.solve(e.b);
  EXPECT_LT(p.norm(), 10 * reference.norm());
}

TEST(AmgSolver, AutoPicksCholmodBelowTheThresholdAndAmgFromIt) {
  EXPECT_EQ(resolveLinearSolver(LinearSolverKind::Auto, kAutoAmgUnknowns - 1), LinearSolverKind::Cholmod);
  EXPECT_EQ(resolveLinearSolver(LinearSolverKind::Auto, kAutoAmgUnknowns), LinearSolverKind::Amg);
  EXPECT_EQ(resolveLinearSolver(LinearSolverKind::Klu, 10 * kAutoAmgUnknowns), LinearSolverKind::Klu);
  // Only a solver that shifts indefinite Hessians may take AMG through auto.
  EXPECT_EQ(autoForStrategy(LinearSolverKind::Auto, true), LinearSolverKind::Auto);
  EXPECT_EQ(autoForStrategy(LinearSolverKind::Auto, false), LinearSolverKind::Cholmod);
  EXPECT_EQ(autoForStrategy(LinearSolverKind::Amg, false), LinearSolverKind::Amg);  // asked for: kept
  Elasticity e;
  NewtonStepOptions o;
  o.kind = LinearSolverKind::Auto;
  NewtonStepSolver s(o);
  ASSERT_TRUE(s.setHessian(e.H));
  Vector p;
  ASSERT_TRUE(s.solve(e.b, p));
  EXPECT_EQ(s.statistics().kind, LinearSolverKind::Cholmod);
  EXPECT_EQ(s.statistics().factorizations, 1);
  EXPECT_GT(s.statistics().solverNonzeros, 0);  // the factor's
}

std::unique_ptr<Minimizer> minimizerFrom(const std::string& element) {
  auto scene = loadSceneFromString("<Scene>\n  " + element + "\n</Scene>\n", "solver.xml");
  scene->linkAndInit();
  return scene->root().findOneComponent<SolverComponent>()->makeMinimizer();
}

TEST(AmgSolver, KinsolSolverTakesAmgAndAutoAndRefusesAnUnknownWordNamingTheField) {
  for (auto [word, kind] :
       {std::pair{"amg", LinearSolverKind::Amg}, std::pair{"auto", LinearSolverKind::Auto}}) {
    auto m = minimizerFrom(std::string(R"(<KinsolSolver linearSolver=")") + word + R"("/>)");
    auto* k = dynamic_cast<KinsolNewtonMinimizer*>(m.get());
    ASSERT_NE(k, nullptr);
    EXPECT_EQ(k->options().linearSolver, kind);
  }
  std::string error;
  try {
    minimizerFrom(R"(<KinsolSolver linearSolver="multigrid"/>)");
  } catch (const InputError& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("linearSolver"), std::string::npos) << error;
  EXPECT_NE(error.find("multigrid"), std::string::npos) << error;
}

TEST(AmgSolver, NewtonOnABlockEndsWhereCholmodEnds) {
  auto block = test::HyperelasticBlock::gravityLoaded(Vec3(0.1, 0.06, 0.06), {10, 6, 6});
  KinsolOptions o;
  o.strategy = KinsolStrategy::Energy;
  o.stop.residualTolerance = 1e-9;
  Vector Xc = block->start, Xa = block->start;
  o.linearSolver = LinearSolverKind::Cholmod;
  const SolveReport c = KinsolNewtonMinimizer(o).minimize(*block->system, Xc, {});
  o.linearSolver = LinearSolverKind::Amg;
  const SolveReport a = KinsolNewtonMinimizer(o).minimize(*block->system, Xa, {});
  ASSERT_TRUE(c.converged) << c.message;
  ASSERT_TRUE(a.converged) << a.message;
  EXPECT_EQ(a.linearSolver, "amg");
  EXPECT_NE(a.message.find("3 components"), std::string::npos) << a.message;
  EXPECT_LT((Xa - Xc).lpNorm<Eigen::Infinity>(), 1e-8 * std::max(1.0, Xc.lpNorm<Eigen::Infinity>()));
}

// The paper's symmetric scene (coarse default mesh), both stages with amg and with
// cholmod: the same shapes to the Newton tolerance (1e-8 N on a ~30 N/m soft tissue).
TEST(AmgSolver, SymmetricSceneEndsWhereCholmodEnds) {
  std::vector<Vector> shapes;
  for (const std::string kind : {"cholmod", "amg"}) {
    LoadOptions options;
    options.overrides.push_back(parseFieldOverride("suture/solver.linearSolver=" + kind));
    options.overrides.push_back(parseFieldOverride("gravity/solver.linearSolver=" + kind));
    options.overrides.push_back(parseFieldOverride("metrics.summary=false"));
    auto scene = loadScene(std::string(SUTURA_SOURCE_DIR) + "/scenes/reduction_symmetric.xml", options);
    scene->linkAndInit();
    const fs::path dir =
        fs::temp_directory_path() / ("sutura-amg-" + kind + "-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    RunContext context(dir, scene->messages());
    scene->run(context);
    std::error_code ec;
    fs::remove_all(dir, ec);
    ASSERT_TRUE(context.converged()) << kind;
    for (const std::string stage : {"suture", "gravity"}) {
      auto states = scene->root().child(stage)->findComponent<MechanicalState>();
      ASSERT_EQ(states.size(), 1u);
      EXPECT_EQ(states.front()->results().solve.linearSolver, kind);
      shapes.push_back(states.front()->positions());
    }
  }
  ASSERT_EQ(shapes.size(), 4u);
  EXPECT_LT((shapes[0] - shapes[2]).lpNorm<Eigen::Infinity>(), 1e-7) << "suture stage, m";
  EXPECT_LT((shapes[1] - shapes[3]).lpNorm<Eigen::Infinity>(), 1e-7) << "gravity stage, m";
}

}  // namespace
}  // namespace sutura
