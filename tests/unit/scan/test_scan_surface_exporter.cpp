// <ScanSurfaceExporter>: one run of scenes/reduction_from_scan.xml writes each stage's skin
// as STL, PLY and OBJ in the scan's frame and unit; the three read back (SurfaceReader) to the
// same triangles and vertices, the PLY's per-vertex signed distance is the ScannedBreast's
// signedDistanceToScan in the scan's unit (about 0 on the skin before surgery, where it lies
// on the scan), and an unknown format is an error naming the field.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "components/scan/ScanSurfaceExporter.h"
#include "components/scan/ScannedBreast.h"
#include "components/scan/SurfaceReader.h"
#include "framework/base/Error.h"
#include "framework/core/SceneLoader.h"
#include "tests/support/TestPaths.h"

namespace sutura {
namespace {

namespace fs = std::filesystem;

// The per-vertex scalar after x, y, z of a binary little-endian PLY written by SurfaceWriter.
std::vector<float> plyScalar(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  const size_t vertexAt = bytes.find("element vertex ");
  const size_t n = std::stoul(bytes.substr(vertexAt + 15));
  EXPECT_NE(bytes.find("property float signed_distance_to_scan\n"), std::string::npos);
  const size_t body = bytes.find("end_header\n") + 11;
  std::vector<float> values(n);
  for (size_t v = 0; v < n; ++v) std::memcpy(&values[v], bytes.data() + body + 16 * v + 12, 4);
  return values;
}

TEST(ScanSurfaceExporter, WritesTheSkinAsStlPlyAndObjThatReadBackAlike) {
  const fs::path dir = fs::temp_directory_path() / ("sutura_scan_export_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto scene = loadScene(test::sourcePath("scenes/reduction_from_scan.xml"));
  scene->linkAndInit();
  RunContext context(dir, scene->messages());
  scene->run(context);
  ASSERT_TRUE(context.converged());
  const ScannedBreast* breast = nullptr;
  const ScanSurfaceExporter* gravity = nullptr;
  for (Component* c : scene->components()) {
    if (auto* b = dynamic_cast<ScannedBreast*>(c)) breast = b;
    if (auto* e = dynamic_cast<ScanSurfaceExporter*>(c); e && e->name() == "gravityScan") gravity = e;
  }
  ASSERT_NE(breast, nullptr);
  ASSERT_NE(gravity, nullptr);
  for (const std::string stem : {"breast", "suture", "gravity"}) {
    const std::string base = (dir / (stem + "_skin_scan.")).string();
    const scan::TriangleSurface stl = scan::readSurface(base + "stl");
    const scan::TriangleSurface ply = scan::readSurface(base + "ply");
    const scan::TriangleSurface obj = scan::readSurface(base + "obj");
    ASSERT_GT(obj.triangles.size(), 100u);
    EXPECT_EQ(ply.triangles, obj.triangles) << stem;
    ASSERT_EQ(ply.vertices.size(), obj.vertices.size()) << stem;
    // STL stores corners per triangle, read back merged where bit-identical in float32 (the
    // sutured lines' two nodes may be): compared corner by corner below.
    EXPECT_LE(stl.vertices.size(), obj.vertices.size()) << stem;
    ASSERT_EQ(stl.triangles.size(), obj.triangles.size()) << stem;
    for (size_t v = 0; v < obj.vertices.size(); ++v) {
      const Vec3& p = obj.vertices[v];
      EXPECT_TRUE(ply.vertices[v] == Vec3(float(p.x()), float(p.y()), float(p.z())).cast<double>())
          << stem << v;
    }
    for (size_t t = 0; t < obj.triangles.size(); ++t)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(stl.vertices[stl.triangles[t][c]], ply.vertices[ply.triangles[t][c]]) << stem << " " << t;
    EXPECT_EQ(plyScalar(base + "ply").size(), obj.vertices.size());
  }
  // The PLY's distance is the breast's, in the scan's unit (mm), vertex for vertex.
  const Vector& x = gravity->stateLink.get()->positions();
  const std::vector<SkinPointField> fields = breast->skinPointFields(x);
  ASSERT_EQ(fields.size(), 1u);
  ASSERT_EQ(fields[0].name, "signedDistanceToScan");
  const scan::TriangleSurface obj = scan::readSurface((dir / "gravity_skin_scan.obj").string());
  const std::vector<float> mm = plyScalar(dir / "gravity_skin_scan.ply");
  double lowest = 0, highest = 0;
  for (size_t v = 0; v < obj.vertices.size(); ++v) {
    // The mesh node at this vertex (the skin's nodes keep the mesh's order).
    const Vec3 model = breast->frame().toModel(obj.vertices[v]);
    int node = -1;
    for (int n = 0; n < static_cast<int>(x.size() / 3); ++n)
      if ((nodeOf(x, n) - model).norm() < 1e-9) node = n;
    ASSERT_GE(node, 0) << v;
    EXPECT_EQ(mm[v], static_cast<float>(fields[0].values[node] * 1000)) << v;
    lowest = std::min(lowest, double(mm[v]));
    highest = std::max(highest, double(mm[v]));
  }
  EXPECT_LT(lowest, -5.0);  // mm: where the wedge was closed the skin lies well inside the scan
  EXPECT_GT(highest, 1.0);
  // Before surgery the skin lies on the scan 1 cm or more in front of the chest (nearer the
  // chest the rim is pulled onto the chest plane, by a share that fades towards the apex).
  const scan::TriangleSurface rest = scan::readSurface((dir / "breast_skin_scan.obj").string());
  const std::vector<float> restMm = plyScalar(dir / "breast_skin_scan.ply");
  int checked = 0, onScan = 0;
  for (size_t v = 0; v < rest.vertices.size(); ++v)
    if (breast->frame().toModel(rest.vertices[v]).y() > 0.01) {
      EXPECT_LT(std::abs(restMm[v]), 0.2) << v;  // mm, as test_scanned_breast's skin radius
      onScan += std::abs(restMm[v]) < 1e-4;
      ++checked;
    }
  EXPECT_GT(checked, 50);
  EXPECT_GT(onScan, checked / 2);
  fs::remove_all(dir);
}

TEST(ScanSurfaceExporter, AnUnknownFormatIsAnErrorNamingTheField) {
  auto scene = loadScene(test::sourcePath("scenes/reduction_from_scan.xml"));
  for (Component* c : scene->components())
    if (auto* e = dynamic_cast<ScanSurfaceExporter*>(c)) e->format.setValue({"stl", "vtk"});
  try {
    scene->linkAndInit();
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("format"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown format 'vtk'"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace sutura
