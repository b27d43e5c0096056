// The topology checks of a scanned surface: repeated vertices merged, collapsed triangles
// dropped, orientation made consistent (and counted), non-manifold edges and non-orientable
// pieces refused with the place named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "components/scan/SurfaceTopology.h"
#include "framework/base/Error.h"
#include "tests/support/TestPaths.h"

namespace sutura::scan {
namespace {

// A closed octahedron, every triangle outward (counter-clockwise seen from outside).
TriangleSurface octahedron() {
  TriangleSurface s;
  s.file = "octahedron.stl";
  s.vertices = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  s.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return s;
}

// Every edge used once in each direction: consistent orientation of a closed surface.
bool consistentlyOriented(const TriangleSurface& s) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : s.triangles)
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
  for (const auto& [edge, count] : directed)
    if (count != 1 || directed.count({edge.second, edge.first}) != 1) return false;
  return true;
}

// Outward when the divergence-theorem volume is positive.
double signedVolume(const TriangleSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles) v += s.vertices[t[0]].dot(s.vertices[t[1]].cross(s.vertices[t[2]])) / 6;
  return v;
}

TEST(SurfaceTopology, AConsistentSurfaceIsLeftAlone) {
  TriangleSurface s = octahedron();
  const SurfaceRepairs r = checkAndRepairSurface(s);
  EXPECT_EQ(r.mergedVertices + r.droppedTriangles + r.flippedTriangles, 0);
  EXPECT_EQ(r.pieces, 1);
  EXPECT_TRUE(r.summary().empty());
  EXPECT_EQ(s.triangles, octahedron().triangles);
}

TEST(SurfaceTopology, FlippedTrianglesAreTurnedToAgreeWithTheirNeighbours) {
  TriangleSurface s = octahedron();
  std::swap(s.triangles[1][1], s.triangles[1][2]);
  std::swap(s.triangles[6][1], s.triangles[6][2]);
  ASSERT_FALSE(consistentlyOriented(s));
  const SurfaceRepairs r = checkAndRepairSurface(s);
  EXPECT_EQ(r.flippedTriangles, 2);  // the minority, not the six that were right
  EXPECT_TRUE(consistentlyOriented(s));
  EXPECT_NEAR(signedVolume(s), 4.0 / 3.0, 1e-15);  // outward again, as the majority was
  EXPECT_NE(r.summary().find("2 triangles flipped"), std::string::npos);
}

TEST(SurfaceTopology, RepeatedVerticesAreMergedSoTheSurfaceIsOneSheet) {
  TriangleSurface s = octahedron();
  s.vertices.push_back(s.vertices[4]);  // the apex again, used by two of its triangles
  s.triangles[0][2] = 6;
  s.triangles[1][2] = 6;
  s.triangles.push_back({0, 6, 6});  // collapses once merged
  const SurfaceRepairs r = checkAndRepairSurface(s);
  EXPECT_EQ(r.mergedVertices, 1);
  EXPECT_EQ(r.droppedTriangles, 1);
  EXPECT_EQ(s.vertices.size(), 6u);
  EXPECT_EQ(s.triangles.size(), 8u);
  EXPECT_TRUE(consistentlyOriented(s));
  EXPECT_EQ(r.pieces, 1);
}

TEST(SurfaceTopology, VerticesCloserThanTheToleranceAreMergedFartherOnesKept) {
  // The octahedron's size (bounding-box diagonal) is 2 sqrt(3): the tolerance 3.46e-5.
  TriangleSurface s = octahedron();
  s.vertices.push_back(s.vertices[4] + Vec3(2e-5, -1e-5, 1e-5));  // 2.4e-5 away: the apex again
  s.triangles[0][2] = 6;
  s.vertices.push_back(s.vertices[5] + Vec3(5e-5, 0, 0));  // 5e-5 away: another vertex
  s.triangles[4][2] = 7;
  const SurfaceRepairs r = checkAndRepairSurface(s);
  EXPECT_NEAR(r.mergeTolerance, 2e-5 * std::sqrt(3.0), 1e-9);
  EXPECT_EQ(r.mergedVertices, 1);
  EXPECT_EQ(s.vertices.size(), 7u);
  EXPECT_EQ(s.triangles[0][2], 4);  // the first of the two, in index order
  EXPECT_NE(r.summary().find("1 vertices merged into another within 3.46e-05"), std::string::npos)
      << r.summary();
  EXPECT_NE(r.summary().find("1e-05 of the scan's size"), std::string::npos) << r.summary();
}

TEST(SurfaceTopology, BoundaryLoopsAreTheRimAndEveryHole) {
  // A closed surface has no loop; the octahedron's upper half (open at z = 0) one, its rim
  // of 4 edges; a triangle missing inside adds one more loop, of 3 edges.
  EXPECT_TRUE(boundaryLoops(octahedron()).empty());
  TriangleSurface s = octahedron();
  s.triangles.erase(s.triangles.begin() + 4, s.triangles.end());  // the lower half: open at z = 0
  auto loops = boundaryLoops(s);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].vertices.size(), 4u);
  EXPECT_NEAR(loops[0].length, 4 * std::sqrt(2.0), 1e-12);
  // The fine sphere less one triangle: its rim, and a loop of 3 round the missing triangle.
  TriangleSurface sphere = readSurface(test::dataPath("scans/sphere_fine.stl"));
  checkAndRepairSurface(sphere);
  ASSERT_EQ(boundaryLoops(sphere).size(), 1u);
  sphere.triangles.erase(sphere.triangles.begin() + 1000);
  loops = boundaryLoops(sphere);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(std::min(loops[0].vertices.size(), loops[1].vertices.size()), 3u);
}

TEST(SurfaceTopology, ANonManifoldEdgeIsRefusedWithItsPlace) {
  TriangleSurface s = octahedron();
  s.vertices.push_back(Vec3(2, 2, 2));
  s.triangles.push_back({0, 2, 6});  // a fin on the edge (1,0,0)-(0,1,0)
  try {
    checkAndRepairSurface(s);
    FAIL() << "a non-manifold edge was accepted";
  } catch (const MeshError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("octahedron.stl"), std::string::npos) << m;
    EXPECT_NE(m.find("non-manifold edge: 3 triangles"), std::string::npos) << m;
    EXPECT_NE(m.find("(1, 0, 0)"), std::string::npos) << m;
    EXPECT_NE(m.find("(0, 1, 0)"), std::string::npos) << m;
  }
}

TEST(SurfaceTopology, AMobiusBandIsRefused) {
  // Six quads around a loop, the last one joined with a half turn.
  TriangleSurface s;
  s.file = "band.obj";
  const int n = 6;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * 3.14159265358979 * k / n;
    s.vertices.push_back(Vec3(std::cos(a), std::sin(a), -0.2));
    s.vertices.push_back(Vec3(std::cos(a), std::sin(a), 0.2));
  }
  for (int k = 0; k < n; ++k) {
    int a = 2 * k, b = 2 * k + 1, c = 2 * ((k + 1) % n), d = c + 1;
    if (k == n - 1) std::swap(c, d);  // the half turn
    s.triangles.push_back({a, c, d});
    s.triangles.push_back({a, d, b});
  }
  EXPECT_THROW(checkAndRepairSurface(s), MeshError);
}

TEST(SurfaceTopology, TheSyntheticScansNeedNoRepair) {
  for (const char* f : {"scans/ptotic.stl", "scans/ptotic.obj", "scans/ptotic.ply", "scans/asymmetric.stl",
                        "scans/asymmetric.obj", "scans/asymmetric.ply", "scans/elongated.stl",
                        "scans/elongated.obj", "scans/elongated.ply"}) {
    TriangleSurface s = readSurface(test::dataPath(f));
    const std::size_t triangles = s.triangles.size();
    const SurfaceRepairs r = checkAndRepairSurface(s);
    EXPECT_EQ(r.flippedTriangles, 0) << f;
    EXPECT_EQ(r.droppedTriangles, 0) << f;
    EXPECT_EQ(r.mergedVertices, 0) << f;
    EXPECT_EQ(s.triangles.size(), triangles) << f;
    EXPECT_EQ(r.pieces, 1) << f;
  }
}

}  // namespace
}  // namespace sutura::scan
