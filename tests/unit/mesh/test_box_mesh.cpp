// makeBoxMesh and <BoxGenerator>: counts, volume, faces, edges, corners, orientation, quality.
#include <gtest/gtest.h>

#include <cmath>

#include "components/loaders/BoxGenerator.h"
#include "framework/core/Scene.h"
#include "framework/mechanics/mesh/BoxMesh.h"
#include "framework/mechanics/mesh/CurveChains.h"
#include "framework/mechanics/mesh/SurfaceExtraction.h"

namespace sutura {
namespace {

TEST(BoxMesh, CountsVolumeAndOrientation) {
  const Vec3 origin(-0.1, 0.2, 0.0), size(0.3, 0.2, 0.1);
  const TetMesh m = mesh::makeBoxMesh(origin, size, {3, 2, 4});
  EXPECT_EQ(m.nodeCount(), 4 * 3 * 5);
  EXPECT_EQ(m.tetCount(), 6 * 3 * 2 * 4);
  EXPECT_NO_THROW(m.validate());
  for (int t = 0; t < m.tetCount(); ++t) ASSERT_GT(m.tetVolume(t), 0) << t;
  EXPECT_NEAR(m.totalVolume(), 0.3 * 0.2 * 0.1, 1e-15);
  // Conforming: the boundary of the whole box is its outer surface only.
  EXPECT_EQ(m.region("boundary").triangles.size(), 2u * 2 * (3 * 2 + 2 * 4 + 3 * 4));
  EXPECT_NEAR(mesh::surfaceArea(m, m.region("boundary").triangles), 2 * (0.06 + 0.02 + 0.03), 1e-14);
  EXPECT_EQ(m.region("all").tets.size(), static_cast<size_t>(m.tetCount()));
}

TEST(BoxMesh, FacesAreOutwardWithTheirNodes) {
  const Vec3 origin(1, 2, 3), size(2, 3, 4);
  const TetMesh m = mesh::makeBoxMesh(origin, size, {2, 3, 2});
  const char* names[3][2] = {{"xmin", "xmax"}, {"ymin", "ymax"}, {"zmin", "zmax"}};
  const int n[3] = {2, 3, 2};
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      const Region& r = m.region(names[a][s]);
      EXPECT_EQ(r.kind, RegionKind::Surface);
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      EXPECT_EQ(r.triangles.size(), static_cast<size_t>(2 * n[b] * n[c])) << names[a][s];
      EXPECT_EQ(r.nodes.size(), static_cast<size_t>((n[b] + 1) * (n[c] + 1))) << names[a][s];
      const double plane = origin[a] + s * size[a];
      for (int node : r.nodes) EXPECT_EQ(m.points(a, node), plane) << names[a][s];
      Vec3 total = Vec3::Zero();
      for (const auto& tri : r.triangles) total += mesh::areaVector(m, tri);
      Vec3 expected = Vec3::Zero();
      expected[a] = (s ? 1 : -1) * size[b] * size[c];
      EXPECT_LT((total - expected).norm(), 1e-12) << names[a][s];
    }
}

TEST(BoxMesh, EdgesAreChainsAndCornersArePoints) {
  const TetMesh m = mesh::makeBoxMesh(Vec3::Zero(), Vec3(1, 2, 3), {4, 2, 3});
  const Region& e = m.region("xmax_zmin");  // runs along y at x = 1, z = 0
  EXPECT_EQ(e.kind, RegionKind::Curve);
  const mesh::CurveChain chain = mesh::singleChain(e);
  EXPECT_FALSE(chain.closed);
  ASSERT_EQ(chain.nodes.size(), 3u);
  for (size_t i = 0; i < chain.nodes.size(); ++i) {
    EXPECT_EQ(m.points.col(chain.nodes[i]), Vec3(1, static_cast<double>(i), 0));
  }
  EXPECT_NEAR(mesh::curveLength(m, e.edges), 2.0, 1e-15);
  EXPECT_EQ(m.region("xmin_ymin").edges.size(), 3u);  // along z
  EXPECT_EQ(m.region("ymax_zmax").edges.size(), 4u);  // along x
  const Region& corner = m.region("xmax_ymin_zmax");
  EXPECT_EQ(corner.kind, RegionKind::Points);
  ASSERT_EQ(corner.nodes.size(), 1u);
  EXPECT_EQ(m.points.col(corner.nodes[0]), Vec3(1, 0, 3));
  int curves = 0, points = 0;
  for (const auto& [name, r] : m.regions) {
    curves += r.kind == RegionKind::Curve;
    points += r.kind == RegionKind::Points;
  }
  EXPECT_EQ(curves, 12);
  EXPECT_EQ(points, 8);
}

TEST(BoxMesh, QualityOfKuhnCubes) {
  const TetMesh m = mesh::makeBoxMesh(Vec3::Zero(), Vec3(1, 1, 1), {2, 2, 2});
  const MeshQuality q = m.quality();
  EXPECT_NEAR(q.minDihedralDegrees, 45.0, 1e-10);
  EXPECT_NEAR(q.maxDihedralDegrees, 90.0, 1e-10);
  EXPECT_NEAR(q.minVolume, 1.0 / 48.0, 1e-15);
  EXPECT_NEAR(q.maxAspectRatio, std::sqrt(3.0) * (1 + std::sqrt(2.0)) / 3, 1e-12);
}

TEST(BoxMesh, BadSizesAreInputErrors) {
  EXPECT_THROW(mesh::makeBoxMesh(Vec3::Zero(), Vec3(1, 0, 1), {1, 1, 1}), InputError);
  EXPECT_THROW(mesh::makeBoxMesh(Vec3::Zero(), Vec3(1, 1, 1), {1, 0, 1}), InputError);
  EXPECT_THROW(mesh::makeBoxMesh(Vec3(NAN, 0, 0), Vec3(1, 1, 1), {1, 1, 1}), InputError);
}

TEST(BoxGenerator, ComponentMakesTheMeshAndChecksItsFields) {
  Scene scene;
  scene.create(
      scene.root(), "BoxGenerator",
      {{"name", "beam"}, {"size", "0.1 0.01 0.02"}, {"divisions", "10 1 2"}, {"origin", "0 -0.005 0"}});
  scene.linkAndInit();
  auto* box = dynamic_cast<BoxGenerator*>(scene.root().component("beam"));
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->mesh().tetCount(), 6 * 10 * 1 * 2);
  EXPECT_NEAR(box->mesh().totalVolume(), 0.1 * 0.01 * 0.02, 1e-15);
  EXPECT_EQ(box->mesh().points.col(box->mesh().region("xmin_ymin_zmin").nodes[0]), Vec3(0, -0.005, 0));
  EXPECT_EQ(box->quality().tetCount, box->mesh().tetCount());
  for (const auto& [field, value] :
       std::vector<std::pair<std::string, std::string>>{{"size", "1 0 1"},
                                                        {"size", "1 1"},
                                                        {"divisions", "1 1"},
                                                        {"divisions", "1 0 1"},
                                                        {"divisions", "1 1 1.5"}}) {
    Scene bad;
    try {
      bad.create(bad.root(), "BoxGenerator", {{field, value}});
      bad.linkAndInit();
      ADD_FAILURE() << field << "=" << value << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  }
}

}  // namespace
}  // namespace sutura
