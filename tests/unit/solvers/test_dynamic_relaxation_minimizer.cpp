// DynamicRelaxationMinimizer on problems with known minimisers: both dampings, infeasible
// regions (the path must stay out of them), non-convergence and the report.
#include <gtest/gtest.h>

#include <cmath>

#include "components/solvers/DynamicRelaxationMinimizer.h"
#include "unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

DynamicRelaxationOptions options(RelaxationDamping d, double tolerance = 1e-9) {
  DynamicRelaxationOptions o;
  o.damping = d;
  o.stop.residualTolerance = tolerance;
  o.stop.stepTolerance = 0;  // these problems are stiff: steps fall below 1e-12 m before forces reach 1e-9 N
  o.stop.maxIterations = 20000;
  return o;
}

class DynamicRelaxation : public ::testing::TestWithParam<RelaxationDamping> {};

TEST_P(DynamicRelaxation, ReachesTheMinimizerOfAQuadratic) {
  test::QuadraticProblem p(test::gridMatrix(12, 9, 1.0), test::smoothVector(108, 2.0));
  Vector X = Vector::Zero(p.size());
  int observed = 0;
  SolveReport r =
      DynamicRelaxationMinimizer(options(GetParam())).minimize(p, X, [&](const IterationRecord& rec) {
        ++observed;
        EXPECT_EQ(rec.iteration, observed);
      });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.residualNorm, 1e-9);
  // |X - X*| <= |A^-1| |grad E| <= 1 m/N x 1e-9 N (smallest eigenvalue of A >= shift = 1 N/m).
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 2e-9);
  EXPECT_EQ(observed, r.iterations);
  EXPECT_EQ(int(r.history.size()), r.iterations);
  EXPECT_EQ(r.solver, "DynamicRelaxationSolver");
  EXPECT_EQ(r.linearSolveSeconds, 0.0);
  EXPECT_LE(r.assemblySeconds, r.seconds);
  EXPECT_DOUBLE_EQ(r.history.back().residualNorm, r.residualNorm);
  EXPECT_NEAR(r.energy, p.value(p.exactMinimizer()), 1e-12);
}

TEST_P(DynamicRelaxation, ReachesTheMinimizerOfAConvexNonQuadraticEnergy) {
  test::ConvexProblem p(test::gridMatrix(10, 10, 0.5), test::smoothVector(100, 0.3), 80.0, 0.02);
  Vector X = Vector::Zero(p.size());
  SolveReport r = DynamicRelaxationMinimizer(options(GetParam())).minimize(p, X, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 4e-9);  // smallest curvature >= 0.5 N/m
}

TEST_P(DynamicRelaxation, StaysOutOfTheInfeasibleRegion) {
  // Compression of 3 (2 mu + lambda): the bar's exact stretch is ~0.07; steps sized for the
  // rest stiffness overshoot into J <= 0.
  const double mu = 10, lambda = 40;
  test::BarrierBarProblem p(20, 0.01, mu, lambda, -3 * (2 * mu + lambda));
  Vector X = p.restPositions();
  double minJ = 1;
  SolveReport r =
      DynamicRelaxationMinimizer(options(GetParam(), 1e-7)).minimize(p, X, [&](const IterationRecord& rec) {
        minJ = std::min(minJ, rec.minJacobian);
        EXPECT_TRUE(std::isfinite(rec.energy));
        EXPECT_TRUE(std::isfinite(rec.residualNorm));
      });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_GT(minJ, 0);
  EXPECT_TRUE(X.allFinite());
  // Curvature of the bar >= (mu + lambda) / h per element, a chain of 20: |dX| <= 20 x 20 h/(mu + lambda) x
  // 1e-7 N.
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(p.minJacobian(X), p.exactStretch(), 1e-8);
}

TEST_P(DynamicRelaxation, ConvergesNextToALogBarrier) {
  test::LogBarrierProblem p(30, 100.0, 1e-4);
  Vector X = p.start();
  SolveReport r =
      DynamicRelaxationMinimizer(options(GetParam())).minimize(p, X, [&](const IterationRecord& rec) {
        EXPECT_GT(rec.minJacobian, 0);
      });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-11);  // curvature >= 100 N/m
}

TEST_P(DynamicRelaxation, OneIterationIsNotConvergedAndSaysWhy) {
  test::ConvexProblem p(test::gridMatrix(10, 10, 0.5), test::smoothVector(100, 0.3), 80.0, 0.02);
  Vector X = Vector::Zero(p.size());
  DynamicRelaxationOptions o = options(GetParam());
  o.stop.maxIterations = 1;
  SolveReport r = DynamicRelaxationMinimizer(o).minimize(p, X, {});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_NE(r.message.find("not converged"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("maxIterations"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("last residuals"), std::string::npos) << r.message;
  Vector g;
  ASSERT_TRUE(p.gradient(X, g));
  EXPECT_DOUBLE_EQ(r.residualNorm, g.lpNorm<Eigen::Infinity>());
  EXPECT_GT(r.residualNorm, 1e-9);
  EXPECT_GT(X.norm(), 0) << "the last iterate is handed back";
}

INSTANTIATE_TEST_SUITE_P(BothDampings, DynamicRelaxation,
                         ::testing::Values(RelaxationDamping::Kinetic, RelaxationDamping::Adaptive),
                         [](const auto& info) { return std::string(toString(info.param)); });

TEST(DynamicRelaxationMinimizer, InfeasibleStartIsReportedNotSolved) {
  test::BarrierBarProblem p(5, 0.01, 10, 40, -1);
  Vector X = p.restPositions();
  X[2] = X[1] - 0.001;
  SolveReport r = DynamicRelaxationMinimizer(options(RelaxationDamping::Kinetic)).minimize(p, X, {});
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("infeasible"), std::string::npos) << r.message;
  EXPECT_EQ(r.iterations, 0);
}

TEST(DynamicRelaxationMinimizer, AStartThatIsAlreadyConvergedTakesNoIteration) {
  test::QuadraticProblem p(test::gridMatrix(5, 5, 1.0), test::smoothVector(25, 1.0));
  Vector X = p.exactMinimizer();
  SolveReport r = DynamicRelaxationMinimizer(options(RelaxationDamping::Kinetic)).minimize(p, X, {});
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.iterations, 0);
  EXPECT_TRUE(r.history.empty());
}

TEST(DynamicRelaxationMinimizer, StepToleranceStopsAStalledRunAsNotConverged) {
  test::QuadraticProblem p(test::gridMatrix(12, 9, 1.0), test::smoothVector(108, 2.0));
  Vector X = Vector::Zero(p.size());
  DynamicRelaxationOptions o = options(RelaxationDamping::Adaptive, 1e-12);
  o.stop.stepTolerance = 1e-6;  // m: far above the steps near a 1e-12 N residual
  SolveReport r = DynamicRelaxationMinimizer(o).minimize(p, X, {});
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("stalled"), std::string::npos) << r.message;
  EXPECT_LE(r.history.back().stepNorm, 1e-6);
}

}  // namespace
}  // namespace sutura
