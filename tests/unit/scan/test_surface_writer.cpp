// The surface writer: each format (binary STL, binary PLY with a vertex scalar, OBJ) read back
// by the project's SurfaceReader gives the same vertices (float32 in STL and PLY, the doubles
// in OBJ) and triangles; a file
// that cannot be written leaves nothing behind, under its name or a temporary one.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <random>

#include "components/scan/SurfaceReader.h"
#include "components/scan/SurfaceWriter.h"
#include "tests/support/TestPaths.h"

namespace sutura::scan {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sutura_surface_writer_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

Vec3 asFloat(const Vec3& p) {
  Vec3 r;
  for (int q = 0; q < 3; ++q) r[q] = static_cast<double>(static_cast<float>(p[q]));
  return r;
}

TEST(SurfaceWriter, EachFormatReadsBackToTheSameSurface) {
  const TriangleSurface scan = readSurface(test::dataPath("scans/ptotic.obj"));
  // Coordinates that float32 does not hold exactly, as a simulation gives them.
  std::vector<Vec3> vertices = scan.vertices;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (Vec3& v : vertices) v += Vec3(jitter(rng), jitter(rng), jitter(rng));
  VertexScalar distance{"signed_distance_to_scan", std::vector<double>(vertices.size())};
  for (size_t v = 0; v < vertices.size(); ++v) distance.values[v] = 0.01 * static_cast<double>(v) - 3;
  for (SurfaceFormat f : {SurfaceFormat::Stl, SurfaceFormat::Ply, SurfaceFormat::Obj}) {
    const fs::path path = scratch(std::string("skin.") + surfaceFormatExtension(f));
    writeSurface(path.string(), f, vertices, scan.triangles, "test surface", &distance);
    const TriangleSurface back = readSurface(path.string());
    ASSERT_EQ(back.triangles.size(), scan.triangles.size()) << path;
    ASSERT_EQ(back.vertices.size(), vertices.size()) << path;  // STL: merged back to the shared ones
    for (size_t t = 0; t < scan.triangles.size(); ++t)
      for (int c = 0; c < 3; ++c) {
        if (f != SurfaceFormat::Stl) {
          EXPECT_EQ(back.triangles[t][c], scan.triangles[t][c]) << path;
        }
        const Vec3 expected = f == SurfaceFormat::Obj ? vertices[scan.triangles[t][c]]
                                                      : asFloat(vertices[scan.triangles[t][c]]);
        const Vec3 got = back.vertices[back.triangles[t][c]];
        ASSERT_TRUE(got == expected) << path << " triangle " << t << " off by "
                                     << (got - expected).transpose();
      }
    for (const auto& entry : fs::directory_iterator(path.parent_path()))
      EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST(SurfaceWriter, PlyCarriesTheVertexScalar) {
  const std::vector<Vec3> v = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const VertexScalar d{"signed_distance_to_scan", {0.5, -1.25, 2}};
  const std::string bytes = encodeSurface(SurfaceFormat::Ply, v, {{0, 1, 2}}, "c", &d);
  EXPECT_NE(bytes.find("format binary_little_endian 1.0\n"), std::string::npos);
  EXPECT_NE(bytes.find("property float signed_distance_to_scan\n"), std::string::npos);
  const size_t body = bytes.find("end_header\n") + 11;
  ASSERT_EQ(bytes.size(), body + 3 * 16 + 13);  // 3 vertices x 4 floats, 1 face (count + 3 int32)
  float second[4];
  std::memcpy(second, bytes.data() + body + 16, sizeof second);
  EXPECT_EQ(second[0], 1.0f);
  EXPECT_EQ(second[3], -1.25f);
  const VertexScalar tooFew{"x", {1}};
  EXPECT_THROW(encodeSurface(SurfaceFormat::Ply, v, {{0, 1, 2}}, "c", &tooFew), std::invalid_argument);
  EXPECT_EQ(surfaceFormatNamed("PLY"), SurfaceFormat::Ply);
  EXPECT_FALSE(surfaceFormatNamed("vtk"));
}

TEST(SurfaceWriter, AFileThatCannotBeWrittenLeavesNothing) {
  const fs::path dir = scratch("blocked");
  fs::create_directories(dir / "skin.stl");  // a folder where the file should go: rename fails
  const std::vector<Vec3> v = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  EXPECT_THROW(writeSurface((dir / "skin.stl").string(), SurfaceFormat::Stl, v, {{0, 1, 2}}),
               std::runtime_error);
  EXPECT_THROW(writeSurface((dir / "missing" / "skin.obj").string(), SurfaceFormat::Obj, v, {{0, 1, 2}}),
               std::runtime_error);
  EXPECT_TRUE(fs::is_directory(dir / "skin.stl"));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 0);
  fs::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace sutura::scan
