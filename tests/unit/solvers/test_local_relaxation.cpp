// Local relaxation (LocalRelaxation.h): Newton steps on the block of unknowns where the
// residual sits, the others held. A sweep lowers the energy, touches only its block and
// leaves X, E and grad E consistent; with the trust region and with the energy line search it
// reaches the same minimiser in fewer global iterations where a few unknowns limit the step,
// and costs nothing where no step is cut short (trust region) or the residual is spread out
// (energy); off, nothing changes.
#include <gtest/gtest.h>

#include <cmath>

#include "components/solvers/KinsolNewtonMinimizer.h"
#include "components/solvers/LocalRelaxation.h"
#include "framework/core/SceneLoader.h"
#include "unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

// A quadratic grid with a strong local nonlinearity at four unknowns (stiffness 1e4
// N/m at 0, falling over L = 1 mm): the Newton model of the whole holds only for steps of
// about L there.
test::ConvexProblem locallyNonlinear() {
  return test::ConvexProblem(test::gridMatrix(20, 20, 0.5), test::smoothVector(400, 0.3), 1e4, 1e-3,
                             {47, 48, 211, 305});
}

// The stiff grid with a double well at four unknowns: c L^2 ((X_i / L)^2 - 1)^2 / 4, its
// stiffness -c at 0, minima near +-L; from X = 0 the Hessian is indefinite there, as at a
// compressed skin's nodes, and the rest of the grid is quadratic.
class GridWithWells : public MinimizationProblem {
 public:
  GridWithWells(double c, double L)
      : A_(test::gridMatrix(20, 20, 0.5)), b_(test::smoothVector(400, 0.3)), c_(c), L_(L) {}
  int size() const override { return int(b_.size()); }
  double value(const Vector& X) override {
    double e = 0.5 * X.dot(A_ * X) - b_.dot(X);
    for (int i : wells_) e += 0.25 * c_ * L_ * L_ * std::pow(std::pow(X[i] / L_, 2) - 1, 2);
    return e;
  }
  bool gradient(const Vector& X, Vector& g) override {
    g = A_ * X - b_;
    for (int i : wells_) g[i] += c_ * X[i] * (std::pow(X[i] / L_, 2) - 1);
    return true;
  }
  bool hessian(const Vector& X, SparseMatrix& H) override {
    H = A_;
    for (int i : wells_) H.coeffRef(i, i) += c_ * (3 * std::pow(X[i] / L_, 2) - 1);
    return true;
  }
  double minJacobian(const Vector&) override { return test::kInf; }

 private:
  SparseMatrix A_;
  Vector b_;
  double c_, L_;
  std::vector<int> wells_{47, 48, 211, 305};
};

KinsolOptions trustRegion(double residualFraction) {
  KinsolOptions o;
  o.strategy = KinsolStrategy::TrustRegion;
  o.linearSolver = LinearSolverKind::Cholmod;
  o.stop.residualTolerance = 1e-9;
  o.relaxation.residualFraction = residualFraction;
  return o;
}

KinsolOptions energy(double residualFraction) {
  KinsolOptions o = trustRegion(residualFraction);
  o.strategy = KinsolStrategy::Energy;
  return o;
}

// Plain and relaxed solves of the same problem from X = 0: the same minimum, the relaxed one in
// fewer iterations with sweeps, its energy never raised.
template <class Problem>
void expectFewerIterationsWithRelaxation(Problem& plain, Problem& relaxed, const KinsolOptions& off,
                                         const KinsolOptions& on) {
  Vector Xp = Vector::Zero(plain.size()), Xr = Xp;
  const SolveReport p = KinsolNewtonMinimizer(off).minimize(plain, Xp, {});
  double previous = relaxed.value(Xr);
  const SolveReport r = KinsolNewtonMinimizer(on).minimize(relaxed, Xr, [&](const IterationRecord& rec) {
    // Never raised, but by round-off: KINSOL takes X + (relaxed - X), the relaxed point to round-off.
    EXPECT_LE(rec.energy, previous + 1e-14 * std::abs(previous)) << "iteration " << rec.iteration;
    previous = rec.energy;
  });
  ASSERT_TRUE(p.converged) << p.message;
  ASSERT_TRUE(r.converged) << r.message;
  // The same minimum (found from the same start by both), to the residual tolerance.
  EXPECT_LT((Xp - Xr).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_NEAR(relaxed.value(Xr), plain.value(Xp), 1e-12 * std::abs(plain.value(Xp)));
  EXPECT_LT(r.iterations, p.iterations) << p.message << "\n" << r.message;
  EXPECT_GT(r.localSweeps, 0);
  EXPECT_EQ(p.localSweeps, 0);
  EXPECT_NE(r.message.find("local relaxation sweeps"), std::string::npos) << r.message;
  EXPECT_EQ(p.message.find("local relaxation"), std::string::npos) << p.message;
  std::printf("%s: %d iterations plain, %d with %ld local sweeps\n", toString(on.strategy), p.iterations,
              r.iterations, r.localSweeps);
}

TEST(LocalRelaxation, ConcentratedMeansAtMostOnePercentOfTheUnknownsAtTheSeedThreshold) {
  LocalRelaxationOptions o;
  o.residualFraction = 0.1;
  const LocalRelaxation relaxation(o);
  Vector g = Vector::Constant(1000, 1e-3);  // below a tenth of the largest
  for (int i = 0; i < 10; ++i) g[7 * i] = (i % 2 ? -1.0 : 1.0) * (0.1 + 0.09 * i);
  EXPECT_TRUE(relaxation.concentrated(g)) << "10 of 1000 unknowns at or above 0.1 |g|";
  g[999] = 0.5;
  EXPECT_FALSE(relaxation.concentrated(g)) << "11 of 1000";
  EXPECT_FALSE(relaxation.concentrated(Vector::Constant(1000, 1.0))) << "all of them";
}

TEST(LocalRelaxation, ASweepLowersTheEnergyMovesOnlyItsBlockAndKeepsTheGradientConsistent) {
  test::ConvexProblem p = locallyNonlinear();
  TimedProblem problem(p);
  Vector X = Vector::Zero(p.size()), g;
  double E = 0;
  ASSERT_TRUE(problem.valueAndGradient(X, E, g));
  const Vector X0 = X, g0 = g;
  const double E0 = E;
  LocalRelaxationOptions o;
  o.maxSweeps = 1;
  o.residualFraction = 0.5;
  LocalRelaxation relaxation(o);
  SparseMatrix H;
  ASSERT_EQ(relaxation.relax(problem, X, E, g, 1e-9, H), 1);
  EXPECT_LT(E, E0);
  EXPECT_DOUBLE_EQ(E, p.value(X));
  Vector fresh;
  ASSERT_TRUE(p.gradient(X, fresh));
  EXPECT_EQ((fresh - g).lpNorm<Eigen::Infinity>(), 0.0);
  // Moved: the seeds (|g0_i| >= 0.5 |g0|) and their one-ring in the grid, nothing else.
  ASSERT_TRUE(p.hessian(X0, H));
  std::vector<char> block(p.size(), 0);
  for (int j = 0; j < p.size(); ++j)
    if (std::abs(g0[j]) >= 0.5 * g0.lpNorm<Eigen::Infinity>())
      for (SparseMatrix::InnerIterator e(H, j); e; ++e) block[e.row()] = 1;
  int moved = 0;
  for (int i = 0; i < p.size(); ++i) {
    if (X[i] != X0[i]) ++moved;
    if (!block[i]) {
      EXPECT_EQ(X[i], X0[i]) << "unknown " << i << " is outside the block";
    }
  }
  EXPECT_GT(moved, 0);
  EXPECT_EQ(relaxation.statistics().sweeps, 1);
  EXPECT_GT(relaxation.statistics().largestBlock, 0);
  EXPECT_LE(relaxation.statistics().largestBlock, 40) << "a tenth of 400 unknowns at most";
}

TEST(LocalRelaxation, AtTheMinimumASweepHasNothingToDo) {
  test::ConvexProblem p = locallyNonlinear();
  TimedProblem problem(p);
  Vector X = p.exactMinimizer(), g;
  double E = 0;
  ASSERT_TRUE(problem.valueAndGradient(X, E, g));
  LocalRelaxation relaxation(LocalRelaxationOptions{});
  SparseMatrix H;
  EXPECT_EQ(relaxation.relax(problem, X, E, g, 1e-6, H), 0) << "|g| " << g.lpNorm<Eigen::Infinity>();
  EXPECT_EQ(X, p.exactMinimizer());
}

TEST(LocalRelaxation, WithTheTrustRegionTheSameMinimumInFewerIterations) {
  GridWithWells plain(1e5, 1e-2), relaxed(1e5, 1e-2);
  expectFewerIterationsWithRelaxation(plain, relaxed, trustRegion(0), trustRegion(0.1));
}

// Energy line search: the shifted Newton steps are cut where the wells' unknowns go from
// their hump to a minimum, and the residual is left on those four (1% of 400).
TEST(LocalRelaxation, WithTheEnergyLineSearchTheSameMinimumInFewerIterations) {
  GridWithWells plain(1e5, 1e-2), relaxed(1e5, 1e-2);
  expectFewerIterationsWithRelaxation(plain, relaxed, energy(0), energy(0.1));
}

TEST(LocalRelaxation, WithTheEnergyLineSearchAProblemNonlinearEverywhereIsNotSlowed) {
  // Nonlinear at every unknown: the first steps leave the residual spread over the grid (no
  // sweep), the last ones on a few unknowns.
  auto make = [] {
    return test::ConvexProblem(test::gridMatrix(20, 20, 0.5), test::smoothVector(400, 0.3), 1e4, 1e-3);
  };
  test::ConvexProblem plain = make(), relaxed = make();
  Vector Xp = Vector::Zero(plain.size()), Xr = Xp;
  const SolveReport p = KinsolNewtonMinimizer(energy(0)).minimize(plain, Xp, {});
  const SolveReport r = KinsolNewtonMinimizer(energy(0.1)).minimize(relaxed, Xr, {});
  ASSERT_TRUE(p.converged) << p.message;
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.iterations, p.iterations) << p.message << "\n" << r.message;
  EXPECT_LT((Xr - relaxed.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-10);
  std::printf("energy, nonlinear everywhere: %d iterations plain, %d with %ld local sweeps\n", p.iterations,
              r.iterations, r.localSweeps);
}

TEST(LocalRelaxation, ModifiedNewtonKeepsItsHessianAndTakesNoSweep) {
  GridWithWells p(1e5, 1e-2);
  KinsolOptions o = energy(0.1);
  o.maxSetupCalls = 5;  // a sweep would overwrite the Hessian modified Newton reuses
  Vector X = Vector::Zero(p.size());
  const SolveReport r = KinsolNewtonMinimizer(o).minimize(p, X, {});
  EXPECT_EQ(r.localSweeps, 0) << r.message;
  EXPECT_EQ(r.message.find("local relaxation"), std::string::npos) << r.message;
}

TEST(LocalRelaxation, AProblemWhoseStepsStayInsideTheRegionTakesNoSweep) {
  test::ConvexProblem p = locallyNonlinear();  // convex: every step is an interior Newton step
  Vector X = Vector::Zero(p.size());
  const SolveReport r = KinsolNewtonMinimizer(trustRegion(0.1)).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NE(r.message.find(" 0 steps on the trust-region boundary"), std::string::npos) << r.message;
  EXPECT_EQ(r.localSweeps, 0) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(LocalRelaxation, KinsolSolverNamesTheFieldOfAFractionOutOfRange) {
  try {
    loadSceneFromString(R"(<Scene><KinsolSolver strategy="trustregion" localRelaxation="1.5"/></Scene>)",
                        "lr.xml")
        ->linkAndInit();
    FAIL() << "localRelaxation 1.5 accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("localRelaxation"), std::string::npos) << what;
    EXPECT_NE(what.find("lr.xml:1"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace sutura
