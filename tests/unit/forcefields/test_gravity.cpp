// GravityTerm: the paper's J3 measured from the rest shape against closed form
// (−m a·(centroid displacement)), derivatives, objectivity (rotating the body, its rest shape
// and the acceleration together), translation (−m a·t), origin independence.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "components/forcefields/Gravity.h"
#include "framework/base/Error.h"
#include "tests/unit/forcefields/ForceFieldTestSupport.h"

namespace sutura {
namespace {

using test::DenseMatrix;

TEST(Gravity, EnergyIsMinusMassTimesAccelerationDotCentroidDisplacement) {
  std::mt19937 rng(2);
  const TetMesh mesh = test::makeBox(2, 3, 2, 0.04, 0.06, 0.05);
  const double rho = 950.0;
  const Vec3 a(0.3, -1.0, -9.81);
  const GravityTerm term(mesh, rho, a);
  EXPECT_NEAR(term.totalMass(), rho * 0.04 * 0.06 * 0.05, 1e-12);
  // For any affine placement x = F X + t, ∫ρ a·(x − X) dV = m a·(F X_c + t − X_c), X_c the
  // centroid.
  std::uniform_real_distribution<double> u(-1, 1);
  Mat3 F = Mat3::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) F(i, j) += 0.3 * u(rng);
  const Vec3 t(0.1, 0.2, -0.3);
  Vector x(3 * mesh.nodeCount());
  for (int n = 0; n < mesh.nodeCount(); ++n) x.segment<3>(3 * n) = F * mesh.points.col(n) + t;
  const auto r = test::assemble(term, x);
  const Vec3 centroid(0.02, 0.03, 0.025);
  EXPECT_NEAR(r.value, -term.totalMass() * a.dot(F * centroid + t - centroid),
              1e-12 * term.totalMass() * a.norm());
  // At the rest shape it is zero (to round-off of the sums).
  EXPECT_NEAR(test::assemble(term, test::flatten(mesh.points), false).value, 0.0,
              1e-14 * term.totalMass() * a.norm() * 0.1);
  // Gradient: the lumped weights; they add up to −m a; the Hessian is zero.
  Vec3 total = Vec3::Zero();
  for (int n = 0; n < mesh.nodeCount(); ++n) total += r.gradient.segment<3>(3 * n);
  EXPECT_LT((total + term.totalMass() * a).norm(), 1e-13 * term.totalMass() * a.norm());
  EXPECT_EQ(r.hessian.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(term.hasConstantHessian());
}

TEST(Gravity, DerivativesMatchCentralDifferences) {
  const TetMesh mesh = test::makeBox(1, 1, 1, 0.02, 0.02, 0.02);
  const GravityTerm term(mesh, 1000.0);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.005, 0.005);
  Vector x = test::flatten(mesh.points);
  for (int i = 0; i < x.size(); ++i) x[i] += u(rng);
  for (int e = 0; e < term.elementCount(); ++e) {
    const Vector xe = test::elementPositions(term, e, x);
    double v = 0;
    Vector g(12);
    DenseMatrix H(12, 12);
    ASSERT_TRUE(term.evaluateElement(e, xe.data(), v, g.data(), H.data()));
    for (int i = 0; i < 12; ++i) {
      Vector xp = xe, xm = xe;
      xp[i] += 1e-6;
      xm[i] -= 1e-6;
      double vp = 0, vm = 0;
      term.evaluateElement(e, xp.data(), vp, nullptr, nullptr);
      term.evaluateElement(e, xm.data(), vm, nullptr, nullptr);
      EXPECT_NEAR((vp - vm) / 2e-6, g[i], 1e-9 * g.norm());
    }
    EXPECT_EQ(H.cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Gravity, RotatingBodyAndGravityTogetherChangesNothing) {
  std::mt19937 rng(6);
  const TetMesh mesh = test::makeBox(2, 2, 1, 0.03, 0.02, 0.01);
  const Vec3 a(0, 0, -9.81);
  const GravityTerm term(mesh, 1000.0, a);
  Vector x = test::flatten(mesh.points) * 1.1;
  const auto r = test::assemble(term, x, false);
  for (int trial = 0; trial < 3; ++trial) {
    const Mat3 R = test::randomRotation(rng);
    TetMesh turned = mesh;
    turned.points = R * mesh.points;
    const GravityTerm rotated(turned, 1000.0, R * a);
    const auto s = test::assemble(rotated, test::transformed(x, R, Vec3::Zero()), false);
    EXPECT_NEAR(s.value, r.value, 1e-12 * std::abs(r.value));
    EXPECT_LT((s.gradient - test::transformed(r.gradient, R, Vec3::Zero())).norm(),
              1e-12 * r.gradient.norm());
  }
  // A translation t changes the energy by −m a·t.
  const Vec3 t(0.0, 0.0, 0.1);
  const auto moved = test::assemble(term, test::transformed(x, Mat3::Identity(), t), false);
  EXPECT_NEAR(moved.value - r.value, -term.totalMass() * a.dot(t), 1e-12);
}

TEST(Gravity, DiffersFromTheAbsoluteFormByTheRestTermExactly) {
  // −ρ a·u = −ρ a·x + ρ a·X: per element −f·Σx + f·ΣX_rest, f = |τ|/4 ρ a.
  const TetMesh mesh = test::makeBox(2, 2, 2, 0.03, 0.02, 0.04);
  const Vec3 a(0.5, -2.0, -9.81);
  const GravityTerm term(mesh, 1000.0, a);
  Vector x = test::flatten(mesh.points) * 1.05;
  for (int i = 0; i < x.size(); ++i) x[i] += 0.001 * std::sin(i);
  double absolute = 0, rest = 0;
  for (int t = 0; t < mesh.tetCount(); ++t) {
    const Vec3 f = 0.25 * mesh.tetVolume(t) * 1000.0 * a;
    for (int n : mesh.tets[t]) {
      absolute -= f.dot(x.segment<3>(3 * n));
      rest += f.dot(mesh.points.col(n));
    }
  }
  EXPECT_NEAR(test::assemble(term, x, false).value, absolute + rest, 1e-15 * std::abs(absolute));
}

TEST(Gravity, RejectsNonFinitePositions) {
  const TetMesh mesh = test::makeBox(1, 1, 1);
  const GravityTerm term(mesh, 1000.0);
  Vector xe = test::elementPositions(term, 0, test::flatten(mesh.points));
  xe[5] = INFINITY;
  double v = 0;
  EXPECT_FALSE(term.evaluateElement(0, xe.data(), v, nullptr, nullptr));
}

}  // namespace
}  // namespace sutura
