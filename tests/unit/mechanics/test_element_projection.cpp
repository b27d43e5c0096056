// Projection of element Hessians onto positive semi-definite matrices (ElementProjection.h)
// and its use by the reduced system: eigenvalues clamped at zero, eigenvectors kept,
// identity on PSD input; only the Hessian changes, not the energy or the gradient.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "framework/base/Error.h"
#include "framework/mechanics/ElementProjection.h"
#include "unit/solvers/HyperelasticBlock.h"

namespace sutura {
namespace {

// Q diag(lambda) Q^T with a random orthogonal Q.
Eigen::MatrixXd withEigenvalues(const Eigen::VectorXd& lambda, unsigned seed,
                                Eigen::MatrixXd* Qout = nullptr) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const int m = int(lambda.size());
  Eigen::MatrixXd A(m, m);
  for (int i = 0; i < m * m; ++i) A.data()[i] = n(rng);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
  if (Qout) *Qout = Q;
  Eigen::MatrixXd H = Q * lambda.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

class ProjectionSizes : public ::testing::TestWithParam<int> {};

TEST_P(ProjectionSizes, ClampsNegativeEigenvaluesAndKeepsTheEigenvectors) {
  const int m = GetParam();
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(m, -3.0, 5.0);  // some negative, some positive
  Eigen::MatrixXd Q;
  Eigen::MatrixXd H = withEigenvalues(lambda, 7u + m, &Q);
  ASSERT_TRUE(projectPositiveSemidefinite(H.data(), m));
  const Eigen::MatrixXd expected = Q * lambda.cwiseMax(0.0).asDiagonal() * Q.transpose();
  EXPECT_LT((H - expected).norm(), 1e-12 * expected.norm());
  EXPECT_EQ((H - H.transpose()).norm(), 0.0);  // exactly symmetric
  const Eigen::VectorXd after = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues();
  EXPECT_GE(after.minCoeff(), -1e-12 * lambda.cwiseAbs().maxCoeff());
  // Eigenvectors of positive eigenvalues kept with their eigenvalue; those of negative ones
  // now in the null space.
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXd q = Q.col(i);
    EXPECT_LT((H * q - std::max(lambda[i], 0.0) * q).norm(), 1e-12 * 5.0) << "eigenvector " << i;
  }
}

TEST_P(ProjectionSizes, LeavesPositiveSemidefiniteMatricesUntouched) {
  const int m = GetParam();
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(m, 0.5, 4.0);
  lambda[0] = 0.0;  // semi-definite: a rigid mode
  const Eigen::MatrixXd H0 = withEigenvalues(lambda, 11u + m);
  Eigen::MatrixXd H = H0;
  EXPECT_FALSE(projectPositiveSemidefinite(H.data(), m));
  EXPECT_EQ((H - H0).norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(ElementSizes, ProjectionSizes, ::testing::Values(3, 6, 9, 12, 5));

TEST(ElementProjection, ZeroMatrixIsLeftAlone) {
  Eigen::Matrix<double, 9, 9> H = Eigen::Matrix<double, 9, 9>::Zero();
  EXPECT_FALSE(projectPositiveSemidefinite(H.data(), 9));
  EXPECT_EQ(H.norm(), 0.0);
}

// A block sheared and squeezed to half its length: some element Hessians are indefinite;
// projected, the reduced Hessian is PSD while the energy and gradient stay bitwise the same,
// projection is limited to the terms named (a label of no term is refused), and switching it
// off restores the exact one.
TEST(ReducedSystemProjection, ChangesOnlyTheHessianAndMakesItPositiveSemidefinite) {
  Mat3 F = Mat3::Identity();
  F(0, 0) = 0.5;  // strong compression: element Hessians of neo-Hookean tets turn indefinite
  F(1, 0) = 0.3;
  auto block = test::HyperelasticBlock::prescribedStretch(Vec3(0.04, 0.03, 0.03), {4, 3, 3}, F);
  ReducedSystem& system = *block->system;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  Vector x = block->mesh.positions();
  for (int n = 0; n < block->mesh.nodeCount(); ++n) x.segment<3>(3 * n) = F * block->mesh.points.col(n);
  Vector X = block->map.reduce(x);
  for (int i = 0; i < X.size(); ++i) X[i] += u(rng);
  ASSERT_GT(system.minJacobian(X), 0.0);

  double E0 = 0, E1 = 0;
  Vector g0, g1;
  SparseMatrix H0, H1, H2;
  ASSERT_TRUE(system.valueAndGradient(X, E0, g0));
  ASSERT_TRUE(system.hessian(X, H0));
  EXPECT_EQ(system.projectedElements(), 0);
  ASSERT_TRUE(system.setHessianProjection(true));
  ASSERT_TRUE(system.valueAndGradient(X, E1, g1));
  ASSERT_TRUE(system.hessian(X, H1));
  EXPECT_GT(system.projectedElements(), 0);
  EXPECT_EQ(E0, E1);
  EXPECT_EQ((g0 - g1).norm(), 0.0);
  const Eigen::MatrixXd D0(H0), D1(H1);
  EXPECT_GT((D1 - D0).norm(), 1e-6 * D0.norm());
  EXPECT_EQ((D1 - D1.transpose()).norm(), 0.0);
  const Vector l1 = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D1).eigenvalues();
  EXPECT_GE(l1.minCoeff(), -1e-10 * l1.cwiseAbs().maxCoeff());
  // The term by its label: the same projection (the block's only term).
  ASSERT_TRUE(system.setHessianProjection(true, {"NeoHookean"}));
  ASSERT_TRUE(system.hessian(X, H2));
  EXPECT_EQ((Eigen::MatrixXd(H2) - D1).norm(), 0.0);
  // A label of no term here would project nothing: refused, naming the field.
  EXPECT_THROW(system.setHessianProjection(true, {"SkinMembrane"}), InputError);
  ASSERT_TRUE(system.setHessianProjection(false));
  ASSERT_TRUE(system.hessian(X, H2));
  EXPECT_EQ((Eigen::MatrixXd(H2) - D0).norm(), 0.0);
}

}  // namespace
}  // namespace sutura
