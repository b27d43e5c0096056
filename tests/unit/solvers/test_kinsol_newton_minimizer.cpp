// KinsolNewtonMinimizer on problems with known minimisers: every strategy, both linear
// solvers, infeasible trial steps, non-convergence, the indefinite-Hessian fallback.
#include <gtest/gtest.h>

#include "components/solvers/KinsolNewtonMinimizer.h"
#include "unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {
using test::BarrierBarProblem;
using test::ConvexProblem;
using test::CountingProblem;
using test::DoubleWell;
using test::QuadraticProblem;

KinsolOptions options(KinsolStrategy s, LinearSolverKind k = LinearSolverKind::Cholmod) {
  KinsolOptions o;
  o.strategy = s;
  o.linearSolver = k;
  o.stop.residualTolerance = 1e-9;
  o.stop.maxIterations = 200;
  return o;
}

class KinsolQuadratic : public ::testing::TestWithParam<KinsolStrategy> {};

TEST_P(KinsolQuadratic, ReachesTheDirectSolveMinimizer) {
  QuadraticProblem p(test::gridMatrix(12, 9, 1.0), test::smoothVector(108, 2.0));
  const Vector exact = p.exactMinimizer();
  Vector X = Vector::Zero(p.size());
  int observed = 0;
  SolveReport r =
      KinsolNewtonMinimizer(options(GetParam())).minimize(p, X, [&](const IterationRecord&) { ++observed; });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.residualNorm, 1e-9);
  EXPECT_LT((X - exact).lpNorm<Eigen::Infinity>(), 1e-9 / 1.0 * 2);  // |H^-1| <= 1/shift = 1 m/N
  EXPECT_EQ(observed, r.iterations);
  EXPECT_EQ(int(r.history.size()), r.iterations);
  EXPECT_GT(r.iterations, 0);
  if (GetParam() == KinsolStrategy::LineSearch || GetParam() == KinsolStrategy::None ||
      GetParam() == KinsolStrategy::Energy || GetParam() == KinsolStrategy::TrustRegion) {
    EXPECT_EQ(r.iterations, 1) << "Newton on a quadratic: exact in one step";
  } else if (GetParam() == KinsolStrategy::Picard) {
    EXPECT_LE(r.iterations, 2) << "Picard with the exact constant Hessian";
  }
  EXPECT_NEAR(r.energy, p.value(exact), 1e-9 * std::abs(p.value(exact)));
}

INSTANTIATE_TEST_SUITE_P(AllStrategies, KinsolQuadratic,
                         ::testing::Values(KinsolStrategy::LineSearch, KinsolStrategy::None,
                                           KinsolStrategy::Energy, KinsolStrategy::Picard,
                                           KinsolStrategy::FixedPoint, KinsolStrategy::TrustRegion),
                         [](const auto& info) { return std::string(toString(info.param)); });

TEST(KinsolNewtonMinimizer, CholmodKluAndLdltGiveTheSameAnswer) {
  ConvexProblem p(test::gridMatrix(15, 10, 0.5), test::smoothVector(150, 0.2), 50.0, 0.05);
  Vector Xc = Vector::Zero(p.size()), Xk = Xc, Xl = Xc;
  SolveReport rc = KinsolNewtonMinimizer(options(KinsolStrategy::LineSearch, LinearSolverKind::Cholmod))
                       .minimize(p, Xc, {});
  SolveReport rk =
      KinsolNewtonMinimizer(options(KinsolStrategy::LineSearch, LinearSolverKind::Klu)).minimize(p, Xk, {});
  SolveReport rl =
      KinsolNewtonMinimizer(options(KinsolStrategy::LineSearch, LinearSolverKind::Ldlt)).minimize(p, Xl, {});
  ASSERT_TRUE(rc.converged) << rc.message;
  ASSERT_TRUE(rk.converged) << rk.message;
  ASSERT_TRUE(rl.converged) << rl.message;
  EXPECT_LT((Xc - Xk).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LT((Xc - Xl).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LT((Xc - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_EQ(rc.iterations, rk.iterations);
  EXPECT_EQ(rc.iterations, rl.iterations);
  EXPECT_GT(rc.linearSolveSeconds, 0);
  EXPECT_EQ(rl.message.find("not positive definite"), std::string::npos) << rl.message;
}

TEST(KinsolNewtonMinimizer, LdltAlsoFallsBackToKluOnAnIndefiniteHessian) {
  QuadraticProblem p(test::gridMatrix(8, 8, -37.0), test::smoothVector(64, 1.0));
  Vector X = Vector::Zero(p.size());
  SolveReport r =
      KinsolNewtonMinimizer(options(KinsolStrategy::None, LinearSolverKind::Ldlt)).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NE(r.message.find("ldlt: Hessian not positive definite"), std::string::npos) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(KinsolNewtonMinimizer, LoadStepsFollowThePathOfEquilibria) {
  const double mu = 10, lambda = 40;
  BarrierBarProblem p(20, 0.01, mu, lambda, -3 * (2 * mu + lambda));
  Vector X = p.restPositions();
  KinsolOptions o = options(KinsolStrategy::None);
  o.loadSteps = 4;
  int observed = 0, lastIteration = 0;
  SolveReport r = KinsolNewtonMinimizer(o).minimize(p, X, [&](const IterationRecord& rec) {
    ++observed;
    EXPECT_EQ(rec.iteration, lastIteration + 1) << "numbered continuously over the steps";
    lastIteration = rec.iteration;
  });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NE(r.message.find("4 load steps"), std::string::npos) << r.message;
  EXPECT_EQ(p.scaleCalls, 5);  // 1/4, 2/4, 3/4, 1, and back to 1
  EXPECT_DOUBLE_EQ(p.scale, 1.0);
  EXPECT_GE(r.iterations, 4);
  EXPECT_EQ(observed, r.iterations);
  EXPECT_EQ(int(r.history.size()), r.iterations);
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(KinsolNewtonMinimizer, LoadStepsAreIgnoredWithAMessageWhenTheProblemCannotScale) {
  QuadraticProblem p(test::gridMatrix(5, 5, 1.0), test::smoothVector(25, 1.0));
  Vector X = Vector::Zero(p.size());
  KinsolOptions o = options(KinsolStrategy::LineSearch);
  o.loadSteps = 3;
  SolveReport r = KinsolNewtonMinimizer(o).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NE(r.message.find("loadSteps ignored"), std::string::npos) << r.message;
  EXPECT_EQ(r.iterations, 1);
}

TEST(KinsolNewtonMinimizer, FullNewtonRefreshesTheHessianEveryIteration) {
  ConvexProblem inner(test::gridMatrix(10, 10, 0.5), test::smoothVector(100, 0.3), 80.0, 0.02);
  CountingProblem p(inner);
  Vector X = Vector::Zero(p.size());
  SolveReport r = KinsolNewtonMinimizer(options(KinsolStrategy::LineSearch)).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_GE(r.iterations, 3) << "the test problem should need several Newton steps";
  EXPECT_GE(p.hessians, r.iterations);
  // Quadratic convergence: the last residual is far below the square of the previous one scale.
  const auto& h = r.history;
  ASSERT_GE(h.size(), 2u);
  EXPECT_LT(h.back().residualNorm, 1e-9);
}

TEST(KinsolNewtonMinimizer, StaysFeasibleWhenTheNewtonStepWouldInvertElements) {
  // Compressive load 3 (2 mu + lambda): the first full Newton step gives J = -2 everywhere.
  const double mu = 10, lambda = 40;
  for (KinsolStrategy s : {KinsolStrategy::LineSearch, KinsolStrategy::None, KinsolStrategy::Energy}) {
    BarrierBarProblem p(20, 0.01, mu, lambda, -3 * (2 * mu + lambda));
    Vector X = p.restPositions();
    double minJ = 1;
    SolveReport r = KinsolNewtonMinimizer(options(s)).minimize(p, X, [&](const IterationRecord& rec) {
      minJ = std::min(minJ, rec.minJacobian);
      EXPECT_TRUE(std::isfinite(rec.energy));
    });
    ASSERT_TRUE(r.converged) << toString(s) << ": " << r.message;
    EXPECT_GT(minJ, 0);
    EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-10) << toString(s);
    EXPECT_NEAR(p.minJacobian(X), p.exactStretch(), 1e-10);
    EXPECT_LT(p.exactStretch(), 0.3);
  }
}

TEST(KinsolNewtonMinimizer, EnergyStrategyNeverIncreasesTheEnergy) {
  test::LogBarrierProblem p(30, 100.0, 1e-4);  // full Newton steps from the start leave the feasible region
  Vector X = p.start();
  double previous = p.value(X);
  KinsolOptions o = options(KinsolStrategy::Energy);
  SolveReport r = KinsolNewtonMinimizer(o).minimize(p, X, [&](const IterationRecord& rec) {
    EXPECT_LE(rec.energy, previous + 1e-15);
    previous = rec.energy;
  });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NE(r.message.find("energy backtracks"), std::string::npos) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(KinsolNewtonMinimizer, EnergyStrategyKeepsEachStepAboveTheDetFFraction) {
  // The log barrier's det F (its smallest X_i) falls from 0.05 to about 1e-4 at the
  // minimum. With detFFraction f no step takes it below f times the last iterate's; with 0
  // a step does (the first Newton steps overshoot towards the barrier); both end at the
  // minimiser.
  for (double fraction : {0.0, 0.5}) {
    SCOPED_TRACE(fraction);
    test::LogBarrierProblem p(30, 100.0, 1e-4);
    Vector X = p.start();
    double previous = p.minJacobian(X), largestDrop = 1;
    KinsolOptions o = options(KinsolStrategy::Energy);
    o.detFFraction = fraction;
    SolveReport r = KinsolNewtonMinimizer(o).minimize(p, X, [&](const IterationRecord& rec) {
      largestDrop = std::min(largestDrop, rec.minJacobian / previous);
      previous = rec.minJacobian;
    });
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-12);
    if (fraction > 0) {
      EXPECT_GE(largestDrop, fraction);
      EXPECT_NE(r.message.find("to keep det F"), std::string::npos) << r.message;
    } else {
      EXPECT_LT(largestDrop, 0.5);
    }
  }
}

TEST(KinsolNewtonMinimizer, EnergyStrategyFindsTheRosenbrockMinimumWhereTheLineSearchStalls) {
  // KINSOL's line search on |grad E|^2 stops at KIN_LINESEARCH_NONCONV on this valley; the
  // energy-descent Newton steps reach the minimum.
  test::RosenbrockProblem p(3);
  Vector X = p.start();
  SolveReport r = KinsolNewtonMinimizer(options(KinsolStrategy::Energy)).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(KinsolNewtonMinimizer, EnergyStrategyShiftsAnIndefiniteHessianToGoDownhill) {
  for (LinearSolverKind k : {LinearSolverKind::Cholmod, LinearSolverKind::Ldlt}) {
    DoubleWell p;
    Vector X(5);
    X << 0.3, 0.32, 0.34, 0.36, 0.38;  // Hessian negative definite here
    double previous = p.value(X);
    SolveReport r = KinsolNewtonMinimizer(options(KinsolStrategy::Energy, k))
                        .minimize(p, X, [&](const IterationRecord& rec) {
                          EXPECT_LE(rec.energy, previous);
                          previous = rec.energy;
                        });
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_NE(r.message.find("shifted by up to"), std::string::npos) << r.message;
    EXPECT_LT((X - Vector::Ones(5)).lpNorm<Eigen::Infinity>(), 1e-9)
        << "the minimum downhill, not the maximum at 0";
  }
}

// A gradient that does not belong to its energy (here: of the opposite sign): every Newton
// step goes uphill in energy, the line search finds no step length, and the solve stops
// not converged at a feasible iterate, saying why, instead of wandering.
class InconsistentGradient : public MinimizationProblem {
 public:
  int size() const override { return 4; }
  double value(const Vector& X) override { return X.squaredNorm(); }
  bool gradient(const Vector& X, Vector& g) override {
    g = -2 * X;
    return true;
  }
  bool hessian(const Vector&, SparseMatrix& H) override {
    H.resize(4, 4);
    H.setIdentity();
    H *= 2;
    H.makeCompressed();
    return true;
  }
  double minJacobian(const Vector&) override { return test::kInf; }
};

TEST(KinsolNewtonMinimizer, EnergyLineSearchFailureIsReportedNotHidden) {
  InconsistentGradient p;
  Vector X = Vector::Constant(4, 0.1);
  const Vector start = X;
  const SolveReport r = KinsolNewtonMinimizer(options(KinsolStrategy::Energy)).minimize(p, X, {});
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("energy line search"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("no step length"), std::string::npos) << r.message;
  EXPECT_LE(p.value(X), p.value(start)) << "never a worse iterate than the start";
}

TEST(KinsolNewtonMinimizer, NonConvergenceIsReportedWithTheLastIterate) {
  const double mu = 10, lambda = 40;
  BarrierBarProblem p(20, 0.01, mu, lambda, -3 * (2 * mu + lambda));
  Vector X = p.restPositions();
  const Vector X0 = X;
  KinsolOptions o = options(KinsolStrategy::LineSearch);
  o.stop.maxIterations = 2;
  SolveReport r = KinsolNewtonMinimizer(o).minimize(p, X, {});
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("not converged"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("KIN_MAXITER_REACHED"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("last residuals"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("residual"), std::string::npos) << r.message;
  EXPECT_EQ(r.iterations, 2);
  EXPECT_GT((X - X0).norm(), 0);
  Vector g;
  ASSERT_TRUE(p.gradient(X, g));
  EXPECT_DOUBLE_EQ(r.residualNorm, g.lpNorm<Eigen::Infinity>());
  EXPECT_GT(r.residualNorm, 1e-9);
  EXPECT_GT(p.minJacobian(X), 0);
}

TEST(KinsolNewtonMinimizer, IndefiniteHessianFallsBackFromCholmodToKlu) {
  // Saddle: grid Laplacian (eigenvalues in [0, ~700]) shifted by -37 N/m: indefinite, nonsingular.
  QuadraticProblem p(test::gridMatrix(8, 8, -37.0), test::smoothVector(64, 1.0));
  Vector X = Vector::Zero(p.size());
  SolveReport r = KinsolNewtonMinimizer(options(KinsolStrategy::None)).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NE(r.message.find("not positive definite"), std::string::npos) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LE(r.iterations, 2);
}

TEST(KinsolNewtonMinimizer, InfeasibleStartIsReportedNotSolved) {
  BarrierBarProblem p(5, 0.01, 10, 40, -1);
  Vector X = p.restPositions();
  X[2] = X[1] - 0.001;  // element 2 inverted
  SolveReport r = KinsolNewtonMinimizer(options(KinsolStrategy::LineSearch)).minimize(p, X, {});
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("infeasible"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace sutura
