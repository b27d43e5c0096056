// The exporters' geometric probes against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "components/exporters/GeometricProbes.h"
#include "framework/base/Error.h"
#include "framework/mechanics/mesh/BoxMesh.h"

namespace sutura {
namespace {

TetMesh flatTriangle() {
  TetMesh m;
  m.points.resize(3, 3);
  m.points.col(0) = Vec3(0, 0, 0);
  m.points.col(1) = Vec3(0.02, 0, 0);
  m.points.col(2) = Vec3(0.005, 0.01, 0);
  return m;
}

Vector apply(const TetMesh& m, const Mat3& F, const Vec3& c = Vec3::Zero()) {
  Vector x(3 * m.nodeCount());
  for (int n = 0; n < m.nodeCount(); ++n) x.segment<3>(3 * n) = F * m.points.col(n) + c;
  return x;
}

TEST(GeometricProbes, TriangleStretchOfHomogeneousDeformations) {
  const TetMesh m = flatTriangle();
  const std::vector<std::array<int, 3>> tri = {{0, 1, 2}};
  // A rigid rotation stretches nothing.
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(triangleMaxStretches(m, apply(m, R, Vec3(1, 2, 3)), tri)[0], 1.0, 1e-12);
  // Stretches 1.3 along x, 0.9 along y (and anything along the normal): largest 1.3.
  const Mat3 D = Vec3(1.3, 0.9, 2.5).asDiagonal();
  EXPECT_NEAR(triangleMaxStretches(m, apply(m, R * D), tri)[0], 1.3, 1e-12);
  // Simple shear by g in the plane: largest stretch (g + sqrt(g^2 + 4)) / 2.
  const double g = 0.4;
  Mat3 S = Mat3::Identity();
  S(0, 1) = g;
  EXPECT_NEAR(triangleMaxStretches(m, apply(m, S), tri)[0], (g + std::sqrt(g * g + 4)) / 2, 1e-12);
}

TEST(GeometricProbes, CurveLengthAndDeviationFromChord) {
  TetMesh m;
  m.points.resize(3, 3);
  m.points.col(0) = Vec3(0, 0, 0);
  m.points.col(1) = Vec3(0.01, 0, 0);
  m.points.col(2) = Vec3(0.02, 0, 0);
  Region curve;
  curve.name = "line";
  curve.kind = RegionKind::Curve;
  curve.edges = {{1, 2}, {0, 1}};  // out of order: the probe orders the chain
  curve.nodes = {0, 1, 2};
  Vector x = m.positions();
  x[3 * 1 + 2] = 0.003;  // the middle node lifted 3 mm
  const CurveProbe p = probeCurve(m, x, curve);
  EXPECT_NEAR(p.restLength, 0.02, 1e-15);
  EXPECT_NEAR(p.length, 2 * std::hypot(0.01, 0.003), 1e-15);
  EXPECT_NEAR(p.chordLength, 0.02, 1e-15);
  ASSERT_TRUE(p.maxChordDeviation.has_value());
  EXPECT_NEAR(*p.maxChordDeviation, 0.003, 1e-15);
  Region points = curve;
  points.kind = RegionKind::Points;
  EXPECT_THROW(probeCurve(m, x, points), MeshError);
}

TEST(GeometricProbes, VolumeCentreAndSize) {
  const TetMesh box = mesh::makeBoxMesh(Vec3(0, 0, 0), Vec3(0.02, 0.03, 0.04), {2, 3, 2});
  EXPECT_NEAR(deformedVolume(box, box.positions()), 0.02 * 0.03 * 0.04, 1e-18);
  const Mat3 F = Vec3(2.0, 1.0, 0.5).asDiagonal();
  EXPECT_NEAR(deformedVolume(box, apply(box, F)), 0.02 * 0.03 * 0.04, 1e-18);  // det F = 1
  EXPECT_NEAR(deformedVolume(box, apply(box, 2 * Mat3::Identity())), 8 * 0.02 * 0.03 * 0.04, 1e-17);
  EXPECT_NEAR(boundingDiagonal(box.positions()), std::sqrt(0.02 * 0.02 + 0.03 * 0.03 + 0.04 * 0.04), 1e-15);
  const Region& top = box.region("zmax");
  const Vec3 c = regionCentre(box.positions(), top);
  EXPECT_NEAR(c.x(), 0.01, 1e-15);
  EXPECT_NEAR(c.y(), 0.015, 1e-15);
  EXPECT_NEAR(c.z(), 0.04, 1e-15);
}

}  // namespace
}  // namespace sutura
