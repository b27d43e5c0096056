// ConjugateGradientMinimizer (the paper's §3.4) on problems with known minimisers: analytic
// and forward-difference gradients, infeasible regions, non-convergence, the cost of the
// forward differences.
#include <gtest/gtest.h>

#include <cmath>

#include "components/solvers/ConjugateGradientMinimizer.h"
#include "unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

ConjugateGradientOptions options(GradientMode m, double tolerance) {
  ConjugateGradientOptions o;
  o.gradient = m;
  o.stop.residualTolerance = tolerance;
  o.stop.stepTolerance = 0;
  o.stop.maxIterations = 5000;
  return o;
}

TEST(ConjugateGradientMinimizer, ReachesTheMinimizerOfAQuadratic) {
  test::QuadraticProblem p(test::gridMatrix(12, 9, 1.0), test::smoothVector(108, 2.0));
  Vector X = Vector::Zero(p.size());
  int observed = 0;
  SolveReport r = ConjugateGradientMinimizer(options(GradientMode::Analytic, 1e-9))
                      .minimize(p, X, [&](const IterationRecord&) { ++observed; });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 2e-9);
  EXPECT_EQ(observed, r.iterations);
  EXPECT_EQ(int(r.history.size()), r.iterations);
  EXPECT_EQ(r.solver, "ConjugateGradientSolver");
  // Linear CG theory: at most n iterations with exact line searches; ours are nearly exact.
  EXPECT_LE(r.iterations, p.size());
  // Energy never increases along the iterations (line search on the energy).
  for (std::size_t k = 1; k < r.history.size(); ++k)
    EXPECT_LE(r.history[k].energy, r.history[k - 1].energy + 1e-12);
}

TEST(ConjugateGradientMinimizer, ReachesTheMinimizerOfAConvexNonQuadraticEnergy) {
  test::ConvexProblem p(test::gridMatrix(10, 10, 0.5), test::smoothVector(100, 0.3), 80.0, 0.02);
  Vector X = Vector::Zero(p.size());
  SolveReport r = ConjugateGradientMinimizer(options(GradientMode::Analytic, 1e-9)).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 4e-9);
}

TEST(ConjugateGradientMinimizer, FindsTheBottomOfTheRosenbrockValley) {
  test::RosenbrockProblem p(3);
  Vector X = p.start();
  SolveReport r = ConjugateGradientMinimizer(options(GradientMode::Analytic, 1e-9)).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(ConjugateGradientMinimizer, StaysOutOfTheInfeasibleRegion) {
  const double mu = 10, lambda = 40;
  test::BarrierBarProblem p(20, 0.01, mu, lambda, -3 * (2 * mu + lambda));
  Vector X = p.restPositions();
  double minJ = 1;
  SolveReport r = ConjugateGradientMinimizer(options(GradientMode::Analytic, 1e-7))
                      .minimize(p, X, [&](const IterationRecord& rec) {
                        minJ = std::min(minJ, rec.minJacobian);
                        EXPECT_TRUE(std::isfinite(rec.energy));
                      });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_GT(minJ, 0);
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(ConjugateGradientMinimizer, ConvergesNextToALogBarrier) {
  test::LogBarrierProblem p(30, 100.0, 1e-4);
  Vector X = p.start();
  SolveReport r = ConjugateGradientMinimizer(options(GradientMode::Analytic, 1e-8)).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(ConjugateGradientMinimizer, ForwardDifferencesReachTheMinimizerToTheirAccuracy) {
  // eps = 1e-8 m: truncation eps |A| / 2 ~ 1e-6 N, round-off 1e-16 |E| / eps ~ 1e-8 N.
  test::QuadraticProblem inner(test::gridMatrix(6, 5, 1.0), test::smoothVector(30, 2.0));
  test::CountingProblem p(inner);
  Vector X = Vector::Zero(p.size());
  SolveReport r =
      ConjugateGradientMinimizer(options(GradientMode::ForwardDifference, 1e-5)).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - inner.exactMinimizer()).lpNorm<Eigen::Infinity>(), 2e-5);
  EXPECT_EQ(p.gradients, 1) << "only the final report asks for the exact gradient";
  // The paper's cost: one energy per unknown per iteration (plus the start and line searches).
  EXPECT_GE(p.values, long(r.iterations + 1) * p.size());
  EXPECT_NE(r.message.find("exact-gradient residual"), std::string::npos) << r.message;
}

TEST(ConjugateGradientMinimizer, ForwardDifferencesStayOutOfTheInfeasibleRegion) {
  const double mu = 10, lambda = 40;
  test::BarrierBarProblem p(10, 0.01, mu, lambda, -3 * (2 * mu + lambda));
  Vector X = p.restPositions();
  SolveReport r = ConjugateGradientMinimizer(options(GradientMode::ForwardDifference, 1e-2))
                      .minimize(p, X, [&](const IterationRecord& rec) { EXPECT_GT(rec.minJacobian, 0); });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-5);
}

TEST(ConjugateGradientMinimizer, OneIterationIsNotConvergedAndSaysWhy) {
  for (GradientMode m : {GradientMode::Analytic, GradientMode::ForwardDifference}) {
    test::ConvexProblem p(test::gridMatrix(10, 10, 0.5), test::smoothVector(100, 0.3), 80.0, 0.02);
    Vector X = Vector::Zero(p.size());
    ConjugateGradientOptions o = options(m, 1e-9);
    o.stop.maxIterations = 1;
    SolveReport r = ConjugateGradientMinimizer(o).minimize(p, X, {});
    EXPECT_FALSE(r.converged) << toString(m);
    EXPECT_EQ(r.iterations, 1);
    EXPECT_NE(r.message.find("not converged"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("last residuals"), std::string::npos) << r.message;
    EXPECT_GT(r.residualNorm, 1e-6);
    EXPECT_LT(p.value(X), p.value(Vector::Zero(p.size())));
  }
}

TEST(ConjugateGradientMinimizer, InfeasibleStartIsReportedNotSolved) {
  test::BarrierBarProblem p(5, 0.01, 10, 40, -1);
  Vector X = p.restPositions();
  X[2] = X[1] - 0.001;
  SolveReport r = ConjugateGradientMinimizer(options(GradientMode::Analytic, 1e-9)).minimize(p, X, {});
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("infeasible"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace sutura
