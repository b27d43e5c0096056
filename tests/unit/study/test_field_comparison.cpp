// The field comparison of the studies (tools/study/FieldComparison.h): interpolation of a
// linear field is exact inside the mesh (and outside with extrapolation), the grid locator
// finds the same tetrahedron as a search of all of them, clamping gives the distance
// outside, and two meshes of the same linear field compare equal whatever their nodes.
#include <gtest/gtest.h>

#include <random>

#include "framework/mechanics/mesh/BoxMesh.h"
#include "tools/study/FieldComparison.h"

namespace sutura::study {
namespace {

const Mat3 kGradient = (Mat3() << 0.3, -0.2, 0.05, 0.1, 0.4, -0.3, -0.25, 0.15, 0.2).finished();
const Vec3 kOffset(0.001, -0.002, 0.003);

Vec3 linear(const Vec3& p) { return kGradient * p + kOffset; }

Vector linearField(const TetMesh& m) {
  Vector u(3 * m.nodeCount());
  for (int n = 0; n < m.nodeCount(); ++n) u.segment<3>(3 * n) = linear(m.points.col(n));
  return u;
}

// A box with its inner nodes moved at random (tetrahedra of unequal shapes, still valid).
TetMesh irregularBox(const std::array<int, 3>& divisions, unsigned seed) {
  TetMesh m = mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.04, 0.03, 0.05), divisions);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  const Vec3 step(0.04 / divisions[0], 0.03 / divisions[1], 0.05 / divisions[2]);
  for (int n = 0; n < m.nodeCount(); ++n) {
    const Vec3 p = m.points.col(n);
    const bool inner = p.x() > 1e-9 && p.x() < 0.04 - 1e-9 && p.y() > 1e-9 && p.y() < 0.03 - 1e-9 &&
                       p.z() > 1e-9 && p.z() < 0.05 - 1e-9;
    if (inner)
      for (int k = 0; k < 3; ++k) m.points(k, n) += jitter(rng) * step[k];
  }
  return m;
}

Eigen::Matrix3Xd randomPoints(int count, const Vec3& lo, const Vec3& hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::Matrix3Xd p(3, count);
  for (int i = 0; i < count; ++i)
    for (int k = 0; k < 3; ++k) p(k, i) = lo[k] + u(rng) * (hi[k] - lo[k]);
  return p;
}

TEST(FieldComparison, LinearFieldIsInterpolatedExactlyInside) {
  const TetMesh m = irregularBox({4, 3, 5}, 3);
  const Eigen::Matrix3Xd points = randomPoints(500, Vec3::Zero(), Vec3(0.04, 0.03, 0.05), 11);
  for (Outside mode : {Outside::Clamp, Outside::Extrapolate}) {
    const Vector u = interpolateField(m, linearField(m), points, mode);
    for (int i = 0; i < points.cols(); ++i)
      EXPECT_LT((u.segment<3>(3 * i) - linear(points.col(i))).norm(), 1e-15) << "point " << i;
  }
}

TEST(FieldComparison, OutsidePointsAreExtrapolatedOrClamped) {
  const TetMesh m = mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.04, 0.03, 0.05), {3, 3, 4});
  const TetLocator locator(m);
  // 1 mm beyond the face x = 0.04: extrapolation is exact for a linear field; clamping
  // returns a point of the face.
  const Vec3 p(0.041, 0.012, 0.021);
  const auto e = locator.locate(p, Outside::Extrapolate);
  ASSERT_GE(e.tet, 0);
  EXPECT_FALSE(e.inside);
  Vec3 u = Vec3::Zero();
  for (int v = 0; v < 4; ++v) u += e.weights[v] * linear(m.points.col(m.tets[e.tet][v]));
  EXPECT_LT((u - linear(p)).norm(), 1e-15);
  const auto c = locator.locate(p, Outside::Clamp);
  EXPECT_FALSE(c.inside);
  // The clamped point is on the face (not its orthogonal projection): at least 1 mm away.
  EXPECT_GE(c.outsideBy, 0.001 - 1e-12);
  EXPECT_LT(c.outsideBy, 0.003);
  EXPECT_NEAR(c.weights.sum(), 1.0, 1e-15);
  EXPECT_GE(c.weights.minCoeff(), 0.0);
  Vec3 q = Vec3::Zero();
  for (int v = 0; v < 4; ++v) q += c.weights[v] * m.points.col(m.tets[c.tet][v]);
  EXPECT_NEAR(q.x(), 0.04, 1e-15);
  // Far outside the grid: still the nearest tetrahedron's face.
  const auto far = locator.locate(Vec3(0.2, 0.012, 0.021), Outside::Clamp);
  ASSERT_GE(far.tet, 0);
  EXPECT_GE(far.outsideBy, 0.16 - 1e-9);
  EXPECT_LT(far.outsideBy, 0.2);
}

TEST(FieldComparison, GridLocatorAgreesWithASearchOfEveryTetrahedron) {
  const TetMesh m = irregularBox({5, 4, 6}, 7);
  const TetLocator locator(m);
  const Eigen::Matrix3Xd points = randomPoints(300, Vec3::Zero(), Vec3(0.04, 0.03, 0.05), 5);
  for (int i = 0; i < points.cols(); ++i) {
    const auto hit = locator.locate(points.col(i));
    ASSERT_TRUE(hit.inside) << "point " << i;
    // The point is inside the tetrahedron found (barycentric weights >= 0, recomputed here).
    const auto& t = m.tets[hit.tet];
    Mat3 d;
    for (int k = 0; k < 3; ++k) d.col(k) = m.points.col(t[k + 1]) - m.points.col(t[0]);
    const Vec3 l = d.inverse() * (points.col(i) - m.points.col(t[0]));
    EXPECT_GE(std::min({1 - l.sum(), l.x(), l.y(), l.z()}), -1e-12) << "point " << i;
  }
}

TEST(FieldComparison, TwoMeshesOfOneLinearFieldAgreeAndAConstantShowsInRmsAndMax) {
  const TetMesh a = irregularBox({3, 3, 4}, 1), b = irregularBox({5, 4, 6}, 2);
  FieldDifference d = compareFields(a, linearField(a), b, linearField(b));
  EXPECT_EQ(d.points, a.nodeCount());
  EXPECT_EQ(d.outsidePoints, 0);
  EXPECT_LT(d.maxDifference, 1e-15);
  // A shifted by a constant c: every point differs by |c|.
  Vector shifted = linearField(a);
  const Vec3 c(3e-4, -4e-4, 0);
  for (int n = 0; n < a.nodeCount(); ++n) shifted.segment<3>(3 * n) += c;
  d = compareFields(a, shifted, b, linearField(b));
  EXPECT_NEAR(d.maxDifference, 5e-4, 1e-15);
  EXPECT_NEAR(d.rmsDifference, 5e-4, 1e-15);
  // At common points (a third set), both interpolated: the same.
  const Eigen::Matrix3Xd points = randomPoints(200, Vec3::Zero(), Vec3(0.04, 0.03, 0.05), 9);
  d = compareFieldsAt(points, a, shifted, b, linearField(b));
  EXPECT_EQ(d.points, 200);
  EXPECT_NEAR(d.rmsDifference, 5e-4, 1e-15);
  // The magnitudes are those of B's field at the points.
  double sum = 0;
  for (int i = 0; i < points.cols(); ++i) sum += linear(points.col(i)).squaredNorm();
  EXPECT_NEAR(d.rmsMagnitude, std::sqrt(sum / 200), 1e-15);
}

}  // namespace
}  // namespace sutura::study
