// The three solvers (every KINSOL linear solver, both relaxation dampings, conjugate
// gradients) reach the same minimiser: on problems with a known answer, and on a
// gravity-loaded neo-Hookean block with its base fixed (ReducedSystem of NeoHookeanTerm +
// GravityTerm + a fixed face), where they must agree with each other.
#include <gtest/gtest.h>

#include <omp.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "components/solvers/ConjugateGradientMinimizer.h"
#include "components/solvers/DynamicRelaxationMinimizer.h"
#include "components/solvers/KinsolNewtonMinimizer.h"
#include "unit/solvers/HyperelasticBlock.h"
#include "unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

struct NamedSolver {
  std::string name;
  std::function<std::unique_ptr<Minimizer>(const StoppingCriteria&)> make;
};

std::vector<NamedSolver> allSolvers() {
  auto kinsol = [](KinsolStrategy s, LinearSolverKind k, bool reuse = true) {
    return [=](const StoppingCriteria& stop) {
      KinsolOptions o;
      o.strategy = s;
      o.linearSolver = k;
      o.reuseFactorization = reuse;
      o.stop = stop;
      return std::unique_ptr<Minimizer>(new KinsolNewtonMinimizer(o));
    };
  };
  auto relaxation = [](RelaxationDamping d) {
    return [=](const StoppingCriteria& stop) {
      DynamicRelaxationOptions o;
      o.damping = d;
      o.stop = stop;
      o.stop.maxIterations = 100000;
      return std::unique_ptr<Minimizer>(new DynamicRelaxationMinimizer(o));
    };
  };
  auto cg = [](const StoppingCriteria& stop) {
    ConjugateGradientOptions o;
    o.stop = stop;
    o.stop.maxIterations = 20000;
    return std::unique_ptr<Minimizer>(new ConjugateGradientMinimizer(o));
  };
  return {{"kinsol-linesearch-cholmod", kinsol(KinsolStrategy::LineSearch, LinearSolverKind::Cholmod)},
          {"kinsol-linesearch-klu", kinsol(KinsolStrategy::LineSearch, LinearSolverKind::Klu)},
          {"kinsol-linesearch-ldlt", kinsol(KinsolStrategy::LineSearch, LinearSolverKind::Ldlt)},
          {"kinsol-none-cholmod", kinsol(KinsolStrategy::None, LinearSolverKind::Cholmod)},
          {"kinsol-energy-cholmod", kinsol(KinsolStrategy::Energy, LinearSolverKind::Cholmod)},
          {"kinsol-energy-cholmod-direct", kinsol(KinsolStrategy::Energy, LinearSolverKind::Cholmod, false)},
          {"relaxation-kinetic", relaxation(RelaxationDamping::Kinetic)},
          {"relaxation-adaptive", relaxation(RelaxationDamping::Adaptive)},
          {"conjugate-gradients", cg}};
}

StoppingCriteria criteria(double force) {
  StoppingCriteria s;
  s.residualTolerance = force;
  s.stepTolerance = 0;
  return s;
}

double maxDifference(const Vector& a, const Vector& b) { return (a - b).lpNorm<Eigen::Infinity>(); }

// Every solver from `start`; each must converge, stay feasible and land within `distance`
// of `expected`.
template <class Problem>
void expectAllReach(Problem& p, const Vector& start, const Vector& expected, double force, double distance) {
  for (const NamedSolver& s : allSolvers()) {
    Vector X = start;
    double minJ = test::kInf;
    SolveReport r = s.make(criteria(force))->minimize(p, X, [&](const IterationRecord& rec) {
      minJ = std::min(minJ, rec.minJacobian);
    });
    EXPECT_TRUE(r.converged) << s.name << ": " << r.message;
    EXPECT_GT(minJ, 0) << s.name;
    EXPECT_LT(maxDifference(X, expected), distance) << s.name;
  }
}

TEST(SolverAgreement, ConvexEnergyWithKnownMinimizer) {
  test::ConvexProblem p(test::gridMatrix(10, 10, 0.5), test::smoothVector(100, 0.3), 80.0, 0.02);
  expectAllReach(p, Vector::Zero(p.size()), p.exactMinimizer(), 1e-9, 4e-9);
}

TEST(SolverAgreement, NeoHookeanBarUnderCompressionThatWouldInvertIt) {
  const double mu = 10, lambda = 40;
  test::BarrierBarProblem p(20, 0.01, mu, lambda, -3 * (2 * mu + lambda));
  expectAllReach(p, p.restPositions(), p.exactMinimizer(), 1e-7, 1e-8);
}

TEST(SolverAgreement, LogBarrierNextToTheInfeasibleRegion) {
  test::LogBarrierProblem p(30, 100.0, 1e-4);
  expectAllReach(p, p.start(), p.exactMinimizer(), 1e-8, 1e-10);
}

// A few hundred tetrahedra: threads only add synchronisation (badly so on a loaded machine).
class SmallBlock : public ::testing::Test {
 protected:
  void SetUp() override {
    threads_ = omp_get_max_threads();
    omp_set_num_threads(1);
  }
  void TearDown() override { omp_set_num_threads(threads_); }
  int threads_ = 1;
};

TEST_F(SmallBlock, UnderPrescribedAffineStretchIsHomogeneous) {
  // Boundary at F X: interior nodes must go to F X too (linear elements, uniform stress).
  Mat3 F;
  F << 1.2, 0.1, 0.0, 0.0, 0.9, 0.05, 0.0, 0.0, 1.1;
  auto block = test::HyperelasticBlock::prescribedStretch(Vec3(0.04, 0.04, 0.04), {4, 4, 4}, F);
  Vector expected = block->mesh.positions();
  for (int n = 0; n < block->mesh.nodeCount(); ++n)
    expected.segment<3>(3 * n) = F * block->mesh.points.col(n);
  ASSERT_EQ(block->system->size(), 3 * 27);  // the 3 x 3 x 3 interior nodes
  const Vector expectedX = block->map.reduce(expected);
  ASSERT_LT(maxDifference(block->positions(expectedX), expected), 1e-15);
  // Nodal stiffness ~ mu h = 10 N/m: 1e-10 N is ~1e-11 m.
  expectAllReach(*block->system, block->start, expectedX, 1e-10, 1e-9);
}

TEST_F(SmallBlock, GravityLoadedNeoHookeanWithItsBaseFixedGivesOneEquilibrium) {
  // 10 cm soft-tissue cube (E = 3 kPa, nu = 0.45, 1000 kg/m^3), base z = 0 clamped, gravity
  // along -y: the cube shears sideways by centimetres. Every solver to 1e-9 N.
  auto block = test::HyperelasticBlock::gravityLoaded(Vec3(0.1, 0.1, 0.1), {3, 3, 3});
  ASSERT_EQ(block->system->size(), 3 * 16 * 3);  // 3 free layers of 4 x 4 nodes
  std::vector<Vector> solutions;
  std::vector<std::string> names;
  for (const NamedSolver& s : allSolvers()) {
    Vector X = block->start;
    SolveReport r = s.make(criteria(1e-9))->minimize(*block->system, X, {});
    EXPECT_TRUE(r.converged) << s.name << ": " << r.message;
    EXPECT_GT(block->system->minJacobian(X), 0) << s.name;
    solutions.push_back(block->positions(X));
    names.push_back(s.name);
  }
  const Vector rest = block->mesh.positions();
  const double sag = maxDifference(solutions[0], rest);
  EXPECT_GT(sag, 5e-3) << "the block must deform visibly (m)";
  EXPECT_LT(sag, 0.1);  // soft tissue: ~9 cm for a 10 cm cube
  // Gravity along -y moves the top to -y.
  double meanDy = 0;
  for (int n = 0; n < block->mesh.nodeCount(); ++n) meanDy += solutions[0][3 * n + 1] - rest[3 * n + 1];
  EXPECT_LT(meanDy, 0);
  for (std::size_t k = 1; k < solutions.size(); ++k)
    EXPECT_LT(maxDifference(solutions[k], solutions[0]), 1e-8) << names[k] << " vs " << names[0];
}

TEST_F(SmallBlock, ReusedFactorisationReachesTheSameEquilibriumWithFewerFactorisations) {
  // The same Newton iterations, the systems solved by CG on an earlier factor: fewer
  // factorisations, the same minimiser (to the force tolerance over the stiffness).
  auto block = test::HyperelasticBlock::gravityLoaded(Vec3(0.1, 0.1, 0.1), {6, 6, 6});
  KinsolOptions o;
  o.strategy = KinsolStrategy::Energy;
  o.stop = criteria(1e-10);
  Vector direct = block->start, reused = block->start;
  o.reuseFactorization = false;
  const SolveReport a = KinsolNewtonMinimizer(o).minimize(*block->system, direct, {});
  o.reuseFactorization = true;
  const SolveReport b = KinsolNewtonMinimizer(o).minimize(*block->system, reused, {});
  ASSERT_TRUE(a.converged) << a.message;
  ASSERT_TRUE(b.converged) << b.message;
  EXPECT_GE(a.factorizations, a.iterations) << a.message;
  EXPECT_LT(b.factorizations, a.factorizations) << b.message;
  EXPECT_NE(b.message.find("steps by CG on a reused factorisation"), std::string::npos) << b.message;
  EXPECT_LT(maxDifference(block->positions(reused), block->positions(direct)), 1e-9);
}

}  // namespace
}  // namespace sutura
