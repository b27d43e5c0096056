// <ScannedBreast>: a sphere exported as STL gives BreastGeometry's mesh to the scan's
// discretisation error, falling as the STL is refined; the model does not depend on the
// scan's own coordinates; the built volume matches the scan's enclosed volume; bad scans
// are InputErrors that say where.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "components/breast/BreastMeshGenerator.h"
#include "components/scan/ScannedBreast.h"
#include "components/scan/SurfaceReader.h"
#include "components/scan/SurfaceWriter.h"
#include "framework/core/SceneLoader.h"
#include "framework/stage/MechanicalState.h"
#include "tests/support/ScanScenes.h"
#include "tests/support/TestPaths.h"

namespace sutura {
namespace {

// tests/data/scans/ptotic.txt
const char* kPtoticMarks =
    R"(nipple="88.5575 35.7867 879.7826" chestPoint="120.0000 -40.0000 900.0000" chestNormal="-0.4912 0.8653 0.1000" up="-0.2454 -0.2476 0.9373")";

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("sutura_scan_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

using test::breastOf;
using test::kSphereMarks;
using test::scanScene;
using test::scanSceneFailure;

TEST(ScannedBreast, SphereAsStlReproducesBreastGeometryWithFallingError) {
  breast::BreastShape sphere;
  sphere.angularLayers = 16;
  const TetMesh exact = breast::generateBreastMesh(sphere);
  double previous = INFINITY, previousVolume = INFINITY;
  for (const char* file : {"scans/sphere_coarse.stl", "scans/sphere_fine.stl"}) {
    auto scene = scanScene(test::dataPath(file), std::string(kSphereMarks) + R"( angularLayers="16")");
    const ScannedBreast& b = breastOf(*scene);
    EXPECT_NEAR(b.shape().radius, 0.09, 1e-5) << file;  // the fitted sphere
    EXPECT_NEAR(b.shape().truncation, 0.02, 1e-5) << file;
    const TetMesh& m = b.mesh();
    ASSERT_EQ(m.nodeCount(), exact.nodeCount()) << file;
    ASSERT_EQ(m.tetCount(), exact.tetCount()) << file;
    double worst = 0;
    for (int v = 0; v < m.nodeCount(); ++v)
      worst = std::max(worst, (m.points.col(v) - exact.points.col(v)).norm());
    const double volumeError = std::abs(m.totalVolume() - exact.totalVolume()) / exact.totalVolume();
    const int apex = m.region("apex").nodes.front();
    std::printf("%s: max node distance %.4f mm, volume error %.2e, apex %.4f mm low\n", file, worst * 1e3,
                volumeError, (sphere.apexHeight() - m.points(1, apex)) * 1e3);
    EXPECT_NEAR(m.points(1, apex), sphere.apexHeight(), worst + 1e-12) << file;
    // The scan's chords lie inside the sphere by their sagitta: below 0.2 mm even coarse.
    EXPECT_LT(worst, 2e-4) << file;
    EXPECT_LT(worst, previous / 3) << file;  // second order in the STL's edge length: ~4x per halving
    EXPECT_LT(volumeError, previousVolume / 3) << file;
    // The scan's enclosed volumes (quadrature over rays) against the exact cap and wedge.
    EXPECT_NEAR(b.preoperativeVolume() / sphere.capVolume(), 1.0, 3e-3) << file;
    EXPECT_NEAR(b.incisedVolume() / sphere.incisedVolume(), 1.0, 3e-3) << file;
    previous = worst;
    previousVolume = volumeError;
  }
  EXPECT_LT(previous, 5e-5);
}

// The symmetric paper scene on the sphere exported as STL against the scene itself: the
// solved shapes after both stages agree to the scan's discretisation error, falling as the
// STL is refined.
TEST(ScannedBreast, SphereAsStlReproducesTheSymmetricScene) {
  std::ifstream in(test::sourcePath("scenes/reduction_symmetric.xml"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string scene = text.str();
  const std::string element = "<BreastGeometry ";
  const size_t at = scene.find(element);
  ASSERT_NE(at, std::string::npos);
  auto solved = [&](const std::string& replacement) {
    std::string xml = scene;
    xml.replace(at, element.size(), replacement);
    if (replacement.find("ScannedBreast") != std::string::npos)  // the sphere's own fields
      for (const std::string field : {"radius=\"0.09\" ", "truncation=\"0.02\" "}) {
        const size_t f = xml.find(field);
        if (f == std::string::npos)
          ADD_FAILURE() << field;
        else
          xml.erase(f, field.size());
      }
    auto s = loadSceneFromString(xml, test::sourcePath("scenes/reduction_symmetric.xml"));
    s->linkAndInit();
    const std::filesystem::path dir = tempPath("symmetric");
    std::filesystem::create_directories(dir);
    RunContext context(dir, s->messages());
    s->run(context);
    EXPECT_TRUE(context.converged());
    std::filesystem::remove_all(dir);
    std::vector<Vector> x;
    for (Component* c : s->components())
      if (auto* state = dynamic_cast<MechanicalState*>(c)) {
        EXPECT_TRUE(state->converged());
        x.push_back(state->positions());
      }
    return x;
  };
  const auto exact = solved("<BreastGeometry angularLayers=\"16\" ");
  ASSERT_EQ(exact.size(), 2u);
  double previous = INFINITY;
  for (const char* file : {"scans/sphere_coarse.stl", "scans/sphere_fine.stl"}) {
    const auto scanned = solved("<ScannedBreast file=\"" + test::dataPath(file) + "\" scale=\"0.001\" " +
                                kSphereMarks + " angularLayers=\"16\" ");
    ASSERT_EQ(scanned.size(), 2u);
    double rms = 0;
    for (int stage = 0; stage < 2; ++stage) {
      ASSERT_EQ(scanned[stage].size(), exact[stage].size());
      rms =
          std::max(rms, std::sqrt((scanned[stage] - exact[stage]).squaredNorm() / (exact[stage].size() / 3)));
    }
    std::printf("%s: solved positions, RMS difference %.4f mm (worst stage)\n", file, rms * 1e3);
    EXPECT_LT(rms, 3e-4) << file;
    EXPECT_LT(rms, previous / 2) << file;
    previous = rms;
  }
}

TEST(ScannedBreast, BuiltVolumeMatchesTheScansEnclosedVolume) {
  // The mesh's chords cut the skin arc: its volume lies a little below the scan's and
  // approaches it under refinement, as BreastGeometry's approaches the exact cap.
  double previous = INFINITY;
  for (int n : {4, 8}) {
    auto scene = scanScene(test::dataPath("scans/ptotic.ply"),
                           std::string(kPtoticMarks) + " resolution=\"" + std::to_string(n) + "\"");
    const ScannedBreast& b = breastOf(*scene);
    const double gap = (b.incisedVolume() - b.mesh().totalVolume()) / b.incisedVolume();
    std::printf("resolution %d: mesh %.2f mL, scan %.2f mL, gap %.4f\n", n, b.mesh().totalVolume() * 1e6,
                b.incisedVolume() * 1e6, gap);
    EXPECT_GT(gap, -2e-3) << n;
    EXPECT_LT(gap, n == 4 ? 0.12 : 0.035) << n;   // BreastGeometry's on its sphere: 7.6% at 4, 2.0% at 8
    EXPECT_LT(std::abs(gap), previous / 3) << n;  // second order in the mesh size
    previous = std::abs(gap);
    // A ptotic breast: the nipple hangs low, so the fold reaches twice as far above it as below.
    EXPECT_GT(b.mesh().points.row(2).maxCoeff(), 0.1);
    EXPECT_GT(b.mesh().points.row(2).minCoeff(), -0.065);
  }
}

TEST(ScannedBreast, ModelDoesNotDependOnTheScansCoordinates) {
  // The same scan, turned and moved (and its marks with it), gives the same model.
  const scan::TriangleSurface s = scan::readSurface(test::dataPath("scans/ptotic.obj"));
  const Mat3 Q = Eigen::AngleAxisd(1.1, Vec3(0.6, 0.2, -0.77).normalized()).toRotationMatrix();
  const Vec3 shift(-300, 25, 1200);
  std::vector<Vec3> moved;
  for (const Vec3& p : s.vertices) moved.push_back(Q * p + shift);
  const std::string a = tempPath("a.stl"), b = tempPath("b.stl");
  scan::writeBinaryStl(a, s.vertices, s.triangles);
  scan::writeBinaryStl(b, moved, s.triangles);
  auto vec = [](const Vec3& v) {
    return std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z());
  };
  const Vec3 nipple(88.5575, 35.7867, 879.7826), chest(120, -40, 900), normal(-0.4912, 0.8653, 0.1),
      up(-0.2454, -0.2476, 0.9373);
  auto marks = [&](const Mat3& R, const Vec3& t) {
    return "nipple=\"" + vec(R * nipple + t) + "\" chestPoint=\"" + vec(R * chest + t) + "\" chestNormal=\"" +
           vec(R * normal) + "\" up=\"" + vec(R * up) + "\" alphaL=\"20\" alphaR=\"40\"";
  };
  auto sa = scanScene(a, marks(Mat3::Identity(), Vec3::Zero()));
  auto sb = scanScene(b, marks(Q, shift));
  std::filesystem::remove(a);
  std::filesystem::remove(b);
  const TetMesh &ma = breastOf(*sa).mesh(), &mb = breastOf(*sb).mesh();
  ASSERT_EQ(ma.nodeCount(), mb.nodeCount());
  ASSERT_EQ(ma.tetCount(), mb.tetCount());
  double worst = 0;
  for (int v = 0; v < ma.nodeCount(); ++v)
    worst = std::max(worst, (ma.points.col(v) - mb.points.col(v)).norm());
  EXPECT_LT(worst, 1e-5);  // m: float32 round-off of the STL coordinates (~1e-4 mm) and of the marks
  // The frame maps a model point back into each scan's coordinates consistently.
  const Vec3 p = ma.points.col(ma.region("apex").nodes.front());
  EXPECT_LT((breastOf(*sb).frame().toScan(p) - (Q * breastOf(*sa).frame().toScan(p) + shift)).norm(), 1e-2);
}

TEST(ScannedBreast, BadScansSayWhere) {
  const std::string sphere = test::dataPath("scans/sphere_coarse.stl");
  // Bad files: the reader's error with the component and the file.
  for (const char* bad : {"empty.stl", "truncated.stl", "nan.obj", "inf.ply"}) {
    const std::string what = scanSceneFailure(test::dataPath(std::string("scans/bad/") + bad), kSphereMarks);
    EXPECT_NE(what.find(bad), std::string::npos) << what;
    EXPECT_NE(what.find("ScannedBreast"), std::string::npos) << what;
  }
  // The wrong unit: metres given for a scan in mm.
  {
    try {
      auto scene = loadSceneFromString("<Scene><ScannedBreast file=\"" + sphere + "\" scale=\"1\" " +
                                       kSphereMarks + "/></Scene>");
      scene->linkAndInit();
      ADD_FAILURE() << "scale 1 accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("probably scale=\"0.001\""), std::string::npos) << e.what();
    }
  }
  // The chest plane 10 mm behind the scan's lower edge: it does not reach the chest.
  {
    const std::string what =
        scanSceneFailure(sphere, R"(nipple="0 70 0" chestPoint="0 -10 0" chestNormal="0 1 0" up="0 0 1")");
    EXPECT_NE(what.find("does not reach the chest plane"), std::string::npos) << what;
    EXPECT_NE(what.find("meridian phi"), std::string::npos) << what;
  }
  // A nipple mark 20 mm in front of the skin.
  {
    const std::string what =
        scanSceneFailure(sphere, R"(nipple="0 90 0" chestPoint="0 0 0" chestNormal="0 1 0" up="0 0 1")");
    EXPECT_NE(what.find("field 'nipple'"), std::string::npos) << what;
    EXPECT_NE(what.find("20.0"), std::string::npos) << what;
  }
  // chestNormal into the chest: nothing in front of it.
  EXPECT_NE(scanSceneFailure(sphere, R"(nipple="0 70 0" chestPoint="0 0 0" chestNormal="0 -1 0" up="0 0 1")")
                .find("field 'chestNormal'"),
            std::string::npos);
  EXPECT_NE(scanSceneFailure(sphere, R"(nipple="0 70 0" chestPoint="0 0 0" chestNormal="0 1 0" up="0 2 0")")
                .find("field 'up'"),
            std::string::npos);

  const scan::TriangleSurface s = scan::readSurface(sphere);
  // Not star-shaped: a second, smaller skin inside the first (every ray crosses twice).
  {
    std::vector<Vec3> v = s.vertices;
    std::vector<std::array<int, 3>> t = s.triangles;
    const int n = static_cast<int>(v.size());
    for (int q = 0; q < n; ++q) v.push_back(Vec3(0, -20, 0) + 0.8 * (v[q] - Vec3(0, -20, 0)));
    for (const auto& tri : s.triangles) t.push_back({tri[0] + n, tri[1] + n, tri[2] + n});
    const std::string path = tempPath("double.stl");
    scan::writeBinaryStl(path, v, t);
    const std::string what = scanSceneFailure(path, kSphereMarks);
    std::filesystem::remove(path);
    EXPECT_NE(what.find("not star-shaped"), std::string::npos) << what;
    EXPECT_NE(what.find("direction"), std::string::npos) << what;
  }
  // A hole: the triangles within 15 mm of a point on the skin's side removed.
  {
    const Vec3 spot = Vec3(0, -20, 0) + 90 * Vec3(-0.7, 0.7, 0).normalized();
    std::vector<std::array<int, 3>> t;
    for (const auto& tri : s.triangles)
      if ((s.vertices[tri[0]] - spot).norm() > 15) t.push_back(tri);
    const std::string path = tempPath("hole.stl");
    scan::writeBinaryStl(path, s.vertices, t);
    const std::string what = scanSceneFailure(path, kSphereMarks);
    std::filesystem::remove(path);
    EXPECT_NE(what.find("1 hole in the skin"), std::string::npos) << what;
    EXPECT_NE(what.find("mm across"), std::string::npos) << what;
    EXPECT_NE(what.find("its centre at ("), std::string::npos) << what;
  }
}

TEST(ScannedBreast, PredictedSkinComesBackInTheScansFrameAndUnit) {
  // The scene on the ptotic scan, run: the skin before surgery written in the scan's frame
  // (mm) lies on the scan; after the stages it has moved, node for node.
  const std::filesystem::path dir = tempPath("run");
  std::filesystem::create_directories(dir);
  auto scene = loadScene(test::sourcePath("scenes/reduction_from_scan.xml"));
  scene->linkAndInit();
  RunContext context(dir, scene->messages());
  scene->run(context);
  ASSERT_TRUE(context.converged());
  const ScannedBreast* breast = nullptr;
  for (Component* c : scene->components())
    if (auto* b = dynamic_cast<ScannedBreast*>(c)) breast = b;
  ASSERT_NE(breast, nullptr);
  const scan::TriangleSurface before = scan::readSurface((dir / "breast_skin_scan.stl").string());
  const scan::TriangleSurface after = scan::readSurface((dir / "gravity_skin_scan.stl").string());
  ASSERT_TRUE(std::filesystem::exists(dir / "suture_skin_scan.stl"));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(before.triangles.size(), after.triangles.size());
  ASSERT_GT(before.triangles.size(), 100u);
  const Vec3 centre(0, -breast->shape().truncation, 0);
  double worst = 0, moved = 0;
  for (size_t t = 0; t < before.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      const Vec3 p = breast->frame().toModel(before.vertices[before.triangles[t][c]]) - centre;
      // Where the scan's ragged edge ends above the chest plane (up to max(2 mm, 2% R) is
      // accepted), each meridian's rim is pulled onto the plane, and its skin with it by a
      // share that fades out towards the apex; away from the rim the skin lies on the scan.
      if (p.y() + centre.y() > 0.01)
        worst = std::max(worst, std::abs(breast->skinRadius(p.normalized()) - p.norm()));
      moved = std::max(
          moved, (after.vertices[after.triangles[t][c]] - before.vertices[before.triangles[t][c]]).norm());
    }
  std::printf("skin before surgery, 1 cm or more in front of the chest: up to %.2e m off the scan\n", worst);
  EXPECT_LT(worst, 2e-4);  // m (float32 of coordinates near 900 mm alone: 1e-7 m)
  EXPECT_GT(moved, 5.0);   // mm: the apex alone moves 13 mm in gravity
  EXPECT_LT(moved, 100.0);
}

}  // namespace
}  // namespace sutura

namespace sutura {
namespace {

// Without chestPoint and chestNormal the chest plane is fitted to the scan's ragged rim: the
// normal within a degree of the plane the synthetic scan was made on, the plane through the
// rim's most anterior point (so the scan reaches it all round), a few mm in front of the true one.
TEST(ScannedBreast, ChestPlaneIsFittedToTheScansRim) {
  const char* marks = R"(nipple="88.5575 35.7867 879.7826" up="-0.2454 -0.2476 0.9373")";
  const auto scene = scanScene(test::dataPath("scans/ptotic.ply"), marks);
  const scan::ScanFrame& frame = breastOf(*scene).frame();
  const Vec3 trueNormal = Vec3(-0.4912, 0.8653, 0.1000).normalized(), truePoint(120, -40, 900);
  const double angle = std::acos(std::min(1.0, frame.axes.col(1).dot(trueNormal))) * 180 / std::numbers::pi;
  EXPECT_LT(angle, 1.0);
  const double offset = (frame.origin - truePoint).dot(trueNormal);  // mm
  EXPECT_GT(offset, 0.0);
  EXPECT_LT(offset, 5.0);
  EXPECT_GT(breastOf(*scene).mesh().tetCount(), 0);
}

TEST(ScannedBreast, ChestPointAndNormalComeTogether) {
  const std::string m = scanSceneFailure(
      test::dataPath("scans/ptotic.ply"),
      R"(nipple="88.5575 35.7867 879.7826" chestPoint="120 -40 900" up="-0.2454 -0.2476 0.9373")");
  EXPECT_NE(m.find("chestNormal"), std::string::npos) << m;
  EXPECT_NE(m.find("together, or neither"), std::string::npos) << m;
}

}  // namespace
}  // namespace sutura

namespace sutura {
namespace {

// On a sphere the signed distance to the scan is the distance to the sphere, r - R: about 0
// on the built skin, +5 mm once every node is moved 5 mm outward along its ray, and what a
// run writes (point array of <stage>_skin.vtu, range in metrics.json) comes from it.
TEST(ScannedBreast, SignedDistanceToTheScanIsTheDistanceToASphere) {
  const auto scene = scanScene(test::dataPath("scans/sphere_fine.stl"),
                               std::string(kSphereMarks) + R"( centreDepth="0.02" angularLayers="16")");
  const ScannedBreast& breast = breastOf(*scene);
  const TetMesh& mesh = breast.mesh();
  const Vec3 centre(0, -0.02, 0);
  const Region& skin = mesh.region("skin");
  Vector x = Eigen::Map<const Vector>(mesh.points.data(), 3 * mesh.nodeCount());
  Vector moved = x;
  for (int v = 0; v < mesh.nodeCount(); ++v) {
    const Vec3 p = mesh.points.col(v) - centre;
    moved.segment<3>(3 * v) = centre + p * (1 + 0.005 / p.norm());
  }
  const std::vector<SkinPointField> atRest = breast.skinPointFields(x), out = breast.skinPointFields(moved);
  ASSERT_EQ(atRest.size(), 1u);
  EXPECT_EQ(atRest[0].name, "signedDistanceToScan");
  EXPECT_EQ(atRest[0].unit, "m");
  int checked = 0;
  for (const auto& t : skin.triangles)
    for (int v : t) {
      if (mesh.points(1, v) < 0.005) continue;  // the rim, where the skin meets the chest
      EXPECT_NEAR(atRest[0].values[v], 0.0, 1e-4) << "node " << v;
      EXPECT_NEAR(out[0].values[v], 0.005, 1e-4) << "node " << v;
      ++checked;
    }
  EXPECT_GT(checked, 50);
  // An interior node: not measured (the field is the skin's).
  for (int v = 0; v < mesh.nodeCount(); ++v) {
    const double r = (mesh.points.col(v) - centre).norm();
    if (r < 0.06 && mesh.points(1, v) > 0.01) {
      EXPECT_EQ(out[0].values[v], 0.0);
      break;
    }
  }
}

}  // namespace
}  // namespace sutura

namespace sutura {
namespace {

// The incision fields are BreastGeometry's, resolutionLeft included: a scan meshed with
// non-matching halves (different node counts on the two cut faces).
TEST(ScannedBreast, ScansTakeNonMatchingHalves) {
  const auto scene =
      scanScene(test::dataPath("scans/ptotic.ply"), std::string(kPtoticMarks) + R"( resolutionLeft="12")");
  const TetMesh& mesh = breastOf(*scene).mesh();
  auto nodes = [&](const std::string& region) {
    std::set<int> n;
    for (const auto& t : mesh.region(region).triangles) n.insert(t.begin(), t.end());
    return n.size();
  };
  EXPECT_GT(nodes("cutLeft"), nodes("cutRight") + 20);
  EXPECT_GT(breastOf(*scene).meshInfo().quality.minDihedralDegrees, 3.0);
}

}  // namespace
}  // namespace sutura
