// The scan surface reader: the same synthetic scan in STL, OBJ and PLY reads alike; a binary
// STL sphere keeps its geometry; every bad file is a MeshError naming the file (and the
// line for the text formats).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "components/scan/SurfaceReader.h"
#include "framework/base/Error.h"
#include "tests/support/TestPaths.h"

namespace sutura::scan {
namespace {

TEST(SurfaceReader, TheThreeFormatsOfOneScanAgree) {
  const TriangleSurface stl = readSurface(test::dataPath("scans/ptotic.stl"));
  const TriangleSurface obj = readSurface(test::dataPath("scans/ptotic.obj"));
  const TriangleSurface ply = readSurface(test::dataPath("scans/ptotic.ply"));
  EXPECT_EQ(obj.triangles.size(), 2167u);
  EXPECT_EQ(stl.triangles.size(), obj.triangles.size());
  EXPECT_EQ(ply.triangles.size(), obj.triangles.size());
  // STL stores vertices per triangle: merged back to the shared ones.
  EXPECT_EQ(stl.vertices.size(), obj.vertices.size());
  ASSERT_EQ(ply.vertices.size(), obj.vertices.size());
  double worst = 0;
  for (size_t v = 0; v < obj.vertices.size(); ++v)
    worst = std::max(worst, (ply.vertices[v] - obj.vertices[v]).norm());
  EXPECT_LT(worst, 2e-4);  // mm: 4 decimals in the OBJ, float32 in the PLY (coordinates near 900 mm)
  for (size_t t = 0; t < obj.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c)
      EXPECT_LT((stl.vertices[stl.triangles[t][c]] - obj.vertices[obj.triangles[t][c]]).norm(), 1e-9);
  }
}

TEST(SurfaceReader, BinaryStlSphereKeepsItsGeometry) {
  const TriangleSurface s = readSurface(test::dataPath("scans/sphere_coarse.stl"));
  EXPECT_EQ(s.triangles.size(), 2120u);
  for (const Vec3& p : s.vertices) EXPECT_NEAR((p - Vec3(0, -20, 0)).norm(), 90.0, 1e-4);
  // Closed fan of every inner vertex: each edge of the cap is shared by at most 2 triangles.
  EXPECT_LT(s.vertices.size(), s.triangles.size());
}

TEST(SurfaceReader, PolygonsNegativeIndicesAndPlyBigEndian) {
  const TriangleSurface quad =
      parseSurface("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4/1/1 -3/2/2 -2 -1\n", "obj", "quad.obj");
  ASSERT_EQ(quad.triangles.size(), 2u);
  EXPECT_EQ(quad.triangles[1], (std::array<int, 3>{0, 2, 3}));
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto bigFloat = [&](float f) {
    unsigned char b[4];
    std::memcpy(b, &f, 4);
    for (int q = 3; q >= 0; --q) ply.push_back(static_cast<char>(b[q]));
  };
  for (float f : {0.f, 0.f, 0.f, 2.f, 0.f, 0.f, 0.f, 3.f, 0.f}) bigFloat(f);
  ply.push_back(3);
  for (int i : {0, 1, 2})
    for (int q = 3; q >= 0; --q) ply.push_back(static_cast<char>(q == 0 ? i : 0));
  const TriangleSurface tri = parseSurface(ply, "ply", "big.ply");
  ASSERT_EQ(tri.vertices.size(), 3u);
  EXPECT_EQ(tri.vertices[1], Vec3(2, 0, 0));
  EXPECT_EQ(tri.vertices[2], Vec3(0, 3, 0));
  EXPECT_EQ(tri.triangles[0], (std::array<int, 3>{0, 1, 2}));
}

TEST(SurfaceReader, BadFilesNameTheFileAndWhat) {
  struct Bad {
    const char* file;
    const char* where;  // file:line (or the file alone for binary formats)
    const char* words;
  };
  for (const Bad& bad :
       {Bad{"empty.stl", "empty.stl", "empty"}, Bad{"truncated.stl", "truncated.stl", "truncated"},
        Bad{"nan.stl", "nan.stl", "triangle 4 has a coordinate that is not finite"},
        Bad{"nan.obj", "nan.obj:6", "coordinate"}, Bad{"inf.ply", "inf.ply:17", "not finite"}}) {
    const std::string path = test::dataPath(std::string("scans/bad/") + bad.file);
    try {
      readSurface(path);
      ADD_FAILURE() << bad.file << " was read";
    } catch (const MeshError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(bad.where), std::string::npos) << what;
      EXPECT_NE(what.find(bad.words), std::string::npos) << what;
    }
  }
  EXPECT_THROW(parseSurface("v 0 0 0\nv 1 0 0\nf 1 2 3\n", "obj", "x.obj"), MeshError);  // index out of range
  EXPECT_THROW(parseSurface("solid x\nfacet normal 0 0 1\n outer loop\n", "stl", "x.stl"),
               MeshError);                                                   // ends early
  EXPECT_THROW(readSurface(test::dataPath("scans/ptotic.txt")), MeshError);  // not a surface format
}

}  // namespace
}  // namespace sutura::scan
