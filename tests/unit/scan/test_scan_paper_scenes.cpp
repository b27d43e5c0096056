// The three paper scenes (reduction_symmetric, reduction_asymmetric, reduction_front_rear)
// run on each synthetic scan (ptotic, asymmetric, elongated) by replacing their
// <BreastGeometry> by a <ScannedBreast> with the scan's marks (tests/data/scans/NAME.txt) and
// the same incision fields: both stages converge, and the predicted skin is written in the
// scan's own frame and unit, the pre-operative one on the scan. Every scan is read in each of
// its three formats (STL, OBJ, PLY) by one of the scenes.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "components/scan/ScannedBreast.h"
#include "components/scan/SurfaceDistance.h"
#include "components/scan/SurfaceReader.h"
#include "framework/base/Error.h"
#include "framework/core/SceneLoader.h"
#include "framework/stage/MechanicalState.h"
#include "tests/support/TestPaths.h"

namespace sutura {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// key="value" lines of a marks file (tests/data/scans/NAME.txt).
std::map<std::string, std::string> marksOf(const std::string& name) {
  std::map<std::string, std::string> marks;
  std::istringstream in(readText(test::dataPath("scans/" + name + ".txt")));
  const std::regex line("^(\\w+)=\"([^\"]*)\"$");
  std::smatch m;
  for (std::string l; std::getline(in, l);)
    if (std::regex_match(l, m, line)) marks[m[1]] = m[2];
  return marks;
}

// The scene's <BreastGeometry .../> replaced by a <ScannedBreast .../> on `file` with the
// scan's frame marks and the element's own incision fields (all but the sphere's radius and
// truncation).
std::string onScan(const std::string& scene, const std::string& file, const std::string& scanName) {
  const std::regex element("<BreastGeometry\\s([^>]*)/>");
  std::smatch m;
  if (!std::regex_search(scene, m, element)) return "";
  std::string fields;
  const std::string attributes = m[1];
  const std::regex attribute("(\\w+)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(attributes.begin(), attributes.end(), attribute);
       it != std::sregex_iterator(); ++it)
    if ((*it)[1] != "radius" && (*it)[1] != "truncation") fields += " " + it->str();
  std::string marks;
  for (const auto& [key, value] : marksOf(scanName))
    if (key != "chestPoints") marks += " " + key + "=\"" + value + "\"";
  std::string xml = scene;
  xml.replace(m.position(0), m.length(0),
              "<ScannedBreast file=\"" + file + "\" scale=\"0.001\"" + marks + fields + "/>");
  return xml;
}

double distanceToSurface(const Vec3& p, const scan::TriangleSurface& s) {
  double best = INFINITY;
  for (const auto& t : s.triangles)
    best = std::min(
        best, std::sqrt(scan::closestPointOnTriangle(p, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]])
                            .squaredDistance));
  return best;
}

struct Case {
  const char* scene;
  const char* scan;
  const char* format;
};

class PaperSceneOnScan : public ::testing::TestWithParam<Case> {};

TEST_P(PaperSceneOnScan, ConvergesAndWritesTheSkinInTheScansFrame) {
  const Case c = GetParam();
  const std::string scenePath = test::sourcePath(std::string("scenes/") + c.scene + ".xml");
  const std::string scanFile = test::dataPath(std::string("scans/") + c.scan + "." + c.format);
  // Only the <BreastGeometry .../> element replaced: the scene's VtuExporters write the skin in
  // the scan's frame too (ScannedBreast surfaceFormats, default stl).
  const std::string xml = onScan(readText(scenePath), scanFile, c.scan);
  ASSERT_FALSE(xml.empty()) << c.scene << " has no <BreastGeometry .../>";
  ASSERT_EQ(xml.find("ScanSurfaceExporter"), std::string::npos);
  auto scene = loadSceneFromString(xml, scenePath);
  scene->linkAndInit();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("sutura_paper_scan_" + std::to_string(::getpid()) + "_" + c.scene + "_" + c.scan + "_" + c.format);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  RunContext context(dir, scene->messages());
  scene->run(context);
  EXPECT_TRUE(context.converged());
  const ScannedBreast* breast = nullptr;
  std::vector<int> iterations;
  for (Component* component : scene->components()) {
    if (auto* b = dynamic_cast<ScannedBreast*>(component)) breast = b;
    if (auto* state = dynamic_cast<MechanicalState*>(component)) {
      EXPECT_TRUE(state->converged()) << state->name();
      iterations.push_back(state->results().solve.iterations);
    }
  }
  ASSERT_NE(breast, nullptr);
  ASSERT_EQ(iterations.size(), 2u);
  for (const char* written : {"breast_skin_scan.stl", "suture_skin_scan.stl", "gravity_skin_scan.stl"})
    EXPECT_TRUE(std::filesystem::exists(dir / written)) << written;
  const scan::TriangleSurface before = scan::readSurface((dir / "breast_skin_scan.stl").string());
  const scan::TriangleSurface after = scan::readSurface((dir / "gravity_skin_scan.stl").string());
  std::filesystem::remove_all(dir);

  // The skin before surgery, written in the scan's coordinates (mm), lies on the scan: within
  // 0.05 mm a centimetre or more in front of the chest plane, within the rim's pull onto the
  // plane (max(2 mm, 2% of the radius)) below that.
  const scan::TriangleSurface scanned = scan::readSurface(scanFile);
  double far = 0, near = 0;
  for (const Vec3& p : before.vertices) {
    const double d = distanceToSurface(p, scanned);
    double& worst = breast->frame().toModel(p).y() > 0.01 ? far : near;
    worst = std::max(worst, d);
  }
  // The predicted skin after gravity: in the scan's frame too, so near the scan (the
  // breast moves by centimetres, not by the scanner's offsets of decimetres to metres).
  double moved = 0;
  for (const Vec3& p : after.vertices) moved = std::max(moved, distanceToSurface(p, scanned));
  const double meshVolume = breast->mesh().totalVolume(), scanVolume = breast->incisedVolume();
  std::printf(
      "%-22s %-10s %-3s iterations suture %2d gravity %2d; volume mesh %6.1f mL, scan %6.1f mL (%+.1f%%), "
      "before incision %6.1f mL; pre-operative skin off the scan: %.3f mm (%.2f mm near the chest); "
      "after gravity up to %.1f mm from it\n",
      c.scene, c.scan, c.format, iterations[0], iterations[1], meshVolume * 1e6, scanVolume * 1e6,
      100 * (meshVolume / scanVolume - 1), breast->preoperativeVolume() * 1e6, far, near, moved);
  EXPECT_LT(far, 0.05);
  EXPECT_LT(near, std::max(2.0, 0.02 * breast->shape().radius * 1e3) + 0.1);
  EXPECT_GT(moved, 2.0);  // mm: it did move
  EXPECT_LT(moved, 60.0);
  // The mesh's chords lie inside the scan's skin: its volume a few % below the scan's.
  EXPECT_LT(meshVolume, scanVolume);
  EXPECT_GT(meshVolume, 0.9 * scanVolume);
}

// surfaceFormats chooses the scan-frame files the VtuExporters bring along: PLY only, or none.
TEST(PaperSceneOnScan, SurfaceFormatsChooseTheScanFrameFiles) {
  const std::string scenePath = test::sourcePath("scenes/reduction_symmetric.xml");
  const std::string xml = onScan(readText(scenePath), test::dataPath("scans/ptotic.ply"), "ptotic");
  for (const std::string formats : {"ply", ""}) {
    std::string text = xml;
    text.replace(text.find("<ScannedBreast "), 15, "<ScannedBreast surfaceFormats=\"" + formats + "\" ");
    auto scene = loadSceneFromString(text, scenePath);
    scene->linkAndInit();
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("sutura_scan_formats_" + std::to_string(::getpid()) + "_" + formats);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    RunContext context(dir, scene->messages());
    scene->run(context);
    EXPECT_TRUE(context.converged());
    for (const char* stem : {"breast", "suture", "gravity"}) {
      EXPECT_EQ(std::filesystem::exists(dir / (std::string(stem) + "_skin_scan.ply")), formats == "ply")
          << stem;
      EXPECT_FALSE(std::filesystem::exists(dir / (std::string(stem) + "_skin_scan.stl"))) << stem;
    }
    EXPECT_TRUE(std::filesystem::exists(dir / "gravity_skin.vtu"));
    std::filesystem::remove_all(dir);
  }
  std::string bad = xml;
  bad.replace(bad.find("<ScannedBreast "), 15, "<ScannedBreast surfaceFormats=\"step\" ");
  auto scene = loadSceneFromString(bad, scenePath);
  try {
    scene->linkAndInit();
    ADD_FAILURE() << "surfaceFormats=step accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "surfaceFormats");
  }
}

// Each scene reads each scan in a different format, each scan in all three.
INSTANTIATE_TEST_SUITE_P(ThreeScenesThreeScans, PaperSceneOnScan,
                         ::testing::Values(Case{"reduction_symmetric", "ptotic", "stl"},
                                           Case{"reduction_symmetric", "asymmetric", "obj"},
                                           Case{"reduction_symmetric", "elongated", "ply"},
                                           Case{"reduction_asymmetric", "ptotic", "obj"},
                                           Case{"reduction_asymmetric", "asymmetric", "ply"},
                                           Case{"reduction_asymmetric", "elongated", "stl"},
                                           Case{"reduction_front_rear", "ptotic", "ply"},
                                           Case{"reduction_front_rear", "asymmetric", "stl"},
                                           Case{"reduction_front_rear", "elongated", "obj"}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.scene).substr(10) + "_" + info.param.scan + "_" +
                                  info.param.format;
                         });

}  // namespace
}  // namespace sutura
