// TetMesh::quality and validate against hand-computed values: the regular tetrahedron,
// the corner tetrahedron, the Kuhn tetrahedron, a sliver, an inverted element.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/base/Error.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

TetMesh single(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TetMesh m;
  m.points.resize(3, 4);
  m.points << a, b, c, d;
  m.tets = {{0, 1, 2, 3}};
  return m;
}

TEST(MeshQuality, RegularTetrahedron) {
  const TetMesh m = single(Vec3(1, 1, 1), Vec3(-1, 1, -1), Vec3(1, -1, -1), Vec3(-1, -1, 1));
  ASSERT_GT(m.tetVolume(0), 0);
  const MeshQuality q = m.quality();
  EXPECT_NEAR(q.minDihedralDegrees, std::acos(1.0 / 3.0) * kDeg, 1e-10);
  EXPECT_NEAR(q.maxDihedralDegrees, std::acos(1.0 / 3.0) * kDeg, 1e-10);
  EXPECT_NEAR(q.maxAspectRatio, 1.0, 1e-12);
  EXPECT_NEAR(q.minVolume, 8.0 / 3.0, 1e-12);  // edge 2√2: V = a³/(6√2)
  EXPECT_EQ(q.tetCount, 1);
  EXPECT_NO_THROW(m.validate());
}

TEST(MeshQuality, CornerTetrahedron) {
  const TetMesh m = single(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ());
  const MeshQuality q = m.quality();
  EXPECT_NEAR(q.minDihedralDegrees, std::acos(1.0 / std::sqrt(3.0)) * kDeg, 1e-10);  // 54.7356°
  EXPECT_NEAR(q.maxDihedralDegrees, 90.0, 1e-10);
  EXPECT_NEAR(q.minVolume, 1.0 / 6.0, 1e-15);
  // R = √3/2, r = 3V/A = 1/(3 + √3): R/(3r) = (1 + √3)/2.
  EXPECT_NEAR(q.maxAspectRatio, (1 + std::sqrt(3.0)) / 2, 1e-12);
}

TEST(MeshQuality, KuhnTetrahedronAndWorstElement) {
  // Kuhn simplex of the unit cube: dihedral angles 45°, 60° and 90°;
  // R = √3/2, faces 1/2, 1/2, √2/2, √2/2: R/(3r) = √3 (1 + √2) / 3.
  TetMesh m = single(Vec3::Zero(), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(1, 1, 1));
  MeshQuality q = m.quality();
  EXPECT_NEAR(q.minDihedralDegrees, 45.0, 1e-10);
  EXPECT_NEAR(q.maxDihedralDegrees, 90.0, 1e-10);
  EXPECT_NEAR(q.maxAspectRatio, std::sqrt(3.0) * (1 + std::sqrt(2.0)) / 3, 1e-12);
  // Add a sliver: a square of side 1 lifted by h = 0.01 at two opposite corners.
  const int base = m.nodeCount();
  m.points.conservativeResize(3, base + 4);
  m.points.col(base + 0) = Vec3(3, 0, 0);
  m.points.col(base + 1) = Vec3(4, 0, 0.01);
  m.points.col(base + 2) = Vec3(4, 1, 0);
  m.points.col(base + 3) = Vec3(3, 1, 0.01);
  m.tets.push_back({base + 0, base + 1, base + 2, base + 3});
  if (m.tetVolume(1) < 0) std::swap(m.tets[1][1], m.tets[1][2]);
  q = m.quality();
  EXPECT_EQ(q.tetCount, 2);
  EXPECT_EQ(q.worstAspectTet, 1);
  EXPECT_EQ(q.minVolumeTet, 1);
  EXPECT_EQ(q.minDihedralTet, 1);
  EXPECT_EQ(q.maxDihedralTet, 1);
  EXPECT_NEAR(q.minVolume, 0.01 / 3.0, 1e-15);  // |det| / 6 = 2h/6
  EXPECT_LT(q.minDihedralDegrees, 2.0);
  EXPECT_GT(q.maxDihedralDegrees, 178.0);
  EXPECT_GT(q.maxAspectRatio, 20.0);
  EXPECT_NO_THROW(m.validate());  // bad, but not degenerate
}

TEST(MeshQuality, InvertedAndDegenerateElementsAreErrorsNamingThem) {
  TetMesh m = single(Vec3::Zero(), Vec3::UnitY(), Vec3::UnitX(), Vec3::UnitZ());
  EXPECT_LT(m.quality().minVolume, 0);
  m.elementIds = {57};
  m.source = "mesh.msh";
  try {
    m.validate();
    FAIL() << "inverted element accepted";
  } catch (const MeshError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("element 57 (tetrahedron 0) of mesh.msh"), std::string::npos) << what;
    EXPECT_NE(what.find("inverted"), std::string::npos) << what;
  }
  TetMesh flat = single(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3(0.3, 0.3, 0.0));
  try {
    flat.validate();
    FAIL() << "flat element accepted";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos) << e.what();
  }
  TetMesh repeated = single(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ());
  repeated.tets[0][3] = 1;
  EXPECT_THROW(repeated.validate(), MeshError);
  TetMesh outOfRange = single(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ());
  outOfRange.tets[0][3] = 4;
  EXPECT_THROW(outOfRange.validate(), MeshError);
  TetMesh nonFinite = single(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3(0, 0, NAN));
  EXPECT_THROW(nonFinite.validate(), MeshError);
}

TEST(MeshQuality, DescriptionListsFiguresAndRegions) {
  TetMesh m = single(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ());
  Region r;
  r.name = "base";
  r.kind = RegionKind::Surface;
  r.triangles = {{0, 2, 1}};
  m.addRegion(r);
  const std::string text = describeMesh(m, m.quality());
  EXPECT_NE(text.find("4 nodes, 1 tetrahedra"), std::string::npos) << text;
  EXPECT_NE(text.find("54.74 to 90 deg"), std::string::npos) << text;
  EXPECT_NE(text.find("base (surface, 1 triangles, 3 nodes)"), std::string::npos) << text;
  EXPECT_NE(text.find("volume 1.667e+05 mL"), std::string::npos) << text;
}

TEST(MeshQuality, DescriptionNamesTheFileOnceAndManyRegionsByNameOnly) {
  TetMesh m = single(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ());
  m.source = "some/folder/mesh.msh";
  for (int i = 0; i < 10; ++i) {
    Region r;
    r.name = "region" + std::to_string(i);
    r.kind = RegionKind::Points;
    r.nodes = {0};
    m.addRegion(r);
  }
  const std::string text = describeMesh(m, m.quality());
  EXPECT_EQ(text.find("mesh.msh"), text.rfind("mesh.msh")) << text;
  EXPECT_NE(text.find("10 regions: region0, region1"), std::string::npos) << text;
  EXPECT_EQ(text.find("(points"), std::string::npos) << text;
}

}  // namespace
}  // namespace sutura
