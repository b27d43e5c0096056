// The energy line search: full Newton steps kept, overshooting steps cut to the exact
// minimiser of a quadratic, infeasible points avoided, uphill directions refused.
#include <gtest/gtest.h>

#include <cmath>

#include "components/solvers/EnergyLineSearch.h"
#include "tests/unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

// E = 1/2 X^T A X - b^T X from X = 0, with its energy and gradient there.
class QuadraticLine : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(timed.valueAndGradient(X, E, g)); }
  Vector newtonStep() const { return test::QuadraticProblem(A, b).exactMinimizer() - X; }
  SparseMatrix A = test::gridMatrix(8, 6, 2.0);
  Vector b = test::smoothVector(48, 1.0);
  test::QuadraticProblem problem{A, b};
  TimedProblem timed{problem};
  Vector X = Vector::Zero(48), g;
  double E = 0;
};

TEST_F(QuadraticLine, TakesTheFullNewtonStep) {
  const LineSearchResult r = backtrackOnEnergy(timed, X, E, g, newtonStep());
  ASSERT_TRUE(r.accepted) << r.message;
  EXPECT_EQ(r.alpha, 1.0);
  EXPECT_EQ(r.trials, 1);
}

TEST_F(QuadraticLine, CutsAnOvershootToTheMinimiserAlongTheLine) {
  // Four times the Newton step: along the line E is a parabola with its minimum at 1/4,
  // which the quadratic interpolation finds at the second trial.
  const LineSearchResult r = backtrackOnEnergy(timed, X, E, g, 4.0 * newtonStep());
  ASSERT_TRUE(r.accepted) << r.message;
  EXPECT_NEAR(r.alpha, 0.25, 1e-12);
  EXPECT_EQ(r.trials, 2);
  EXPECT_LT(r.energy, E);
}

// The separable log barrier of SolverTestProblems.h from its start, with its energy and
// gradient there; its det F is the smallest X_i.
class BarrierLine : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(timed.valueAndGradient(X, E, g)); }
  test::LogBarrierProblem p{10, 100.0, 1e-4};
  TimedProblem timed{p};
  const Vector X = p.start();
  Vector g;
  double E = 0;
};

TEST_F(BarrierLine, StaysFeasibleAcrossABarrier) {
  // E = sum k/2 (x - a)^2 - m ln x is infinite for x <= 0; a step to x = -1 must be cut to
  // a point with x > 0 and lower energy.
  const Vector step = Vector::Constant(10, -1.0) - X;
  ASSERT_LT(g.dot(step), 0);
  const LineSearchResult r = backtrackOnEnergy(timed, X, E, g, step);
  ASSERT_TRUE(r.accepted) << r.message;
  EXPECT_GT(r.infeasible, 0);
  EXPECT_GT((X + r.alpha * step).minCoeff(), 0);
  EXPECT_LE(r.energy, E + 1e-4 * r.alpha * g.dot(step));
}

TEST_F(BarrierLine, DetFFractionKeepsOneStepFromTakingDetFMostOfTheWayToZero) {
  // The step to the log barrier's minimiser lowers the energy and takes every X_i (the
  // problem's det F) from 0.05 to about 1e-4: accepted whole without a fraction; with 0.5,
  // cut to a point whose smallest X_i is at least half the start's, still downhill.
  const Vector step = p.exactMinimizer() - X;
  ASSERT_LT(p.exactMinimizer().maxCoeff(), 0.01 * X.minCoeff());

  const LineSearchResult whole = backtrackOnEnergy(timed, X, E, g, step);
  ASSERT_TRUE(whole.accepted) << whole.message;
  EXPECT_EQ(whole.alpha, 1.0);
  EXPECT_EQ(whole.belowDetF, 0);

  const LineSearchResult kept = backtrackOnEnergy(timed, X, E, g, step, 0.5);
  ASSERT_TRUE(kept.accepted) << kept.message;
  EXPECT_LT(kept.alpha, 1.0);
  EXPECT_GT(kept.belowDetF, 0);
  EXPECT_GE((X + kept.alpha * step).minCoeff(), 0.5 * X.minCoeff());
  EXPECT_LE(kept.energy, E + 1e-4 * kept.alpha * g.dot(step));
}

TEST_F(BarrierLine, GivesTheAcceptedPointsGradientAndDetFAndTakesAKnownDetF) {
  // The same cut step, its trials evaluated with their gradient: the one returned is the
  // accepted point's, and so is the det F. X's det F given by the caller gives the same search.
  const Vector step = p.exactMinimizer() - X;
  Vector acceptedG;
  const LineSearchResult r = backtrackOnEnergy(timed, X, E, g, step, 0.5, 1e-10, X.minCoeff(), &acceptedG);
  const LineSearchResult plain = backtrackOnEnergy(timed, X, E, g, step, 0.5);
  ASSERT_TRUE(r.accepted) << r.message;
  EXPECT_EQ(r.alpha, plain.alpha);
  EXPECT_EQ(r.energy, plain.energy);
  const Vector accepted = X + r.alpha * step;
  Vector fresh;
  ASSERT_TRUE(p.gradient(accepted, fresh));
  EXPECT_EQ((acceptedG - fresh).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ(r.minJacobian, p.minJacobian(accepted));
  EXPECT_TRUE(std::isnan(backtrackOnEnergy(timed, X, E, g, step).minJacobian))
      << "no det F rule: not computed";
}

TEST_F(QuadraticLine, RefusesAnUphillDirection) {
  const LineSearchResult r = backtrackOnEnergy(timed, X, E, g, g);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("not a descent direction"), std::string::npos) << r.message;
  EXPECT_EQ(r.trials, 0);
}

}  // namespace
}  // namespace sutura
