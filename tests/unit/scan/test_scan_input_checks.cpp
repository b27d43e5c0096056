// What <ScannedBreast> checks of its input beyond the file itself, each failure an InputError
// naming the file, the component, the field and where (in the scan's coordinates and unit):
// a chest plane that cuts through the breast, vertices repeated within a tolerance (merged),
// a hole in the skin however small (found in the triangles), the ragged rim pulled onto the
// chest plane (an info line: by how much at most, and where), and the chest plane fitted to
// points marked on the chest (chestPoints).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>

#include "components/scan/ScannedBreast.h"
#include "components/scan/SurfaceReader.h"
#include "components/scan/SurfaceTopology.h"
#include "components/scan/SurfaceWriter.h"
#include "framework/core/SceneLoader.h"
#include "tests/support/ScanScenes.h"
#include "tests/support/TestPaths.h"

namespace sutura {
namespace {

using test::breastOf;
using test::kSphereMarks;
using test::scanScene;
using test::scanSceneFailure;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("sutura_scan_checks_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// The message of a scene on a surface written to a temporary binary STL.
std::string failureOn(const scan::TriangleSurface& s, const std::string& name,
                      const std::string& attributes) {
  const std::string path = tempPath(name);
  scan::writeBinaryStl(path, s.vertices, s.triangles);
  const std::string what = scanSceneFailure(path, attributes);
  std::filesystem::remove(path);
  return what;
}

// key="value" lines of tests/data/scans/NAME.txt.
std::map<std::string, std::string> marksOf(const std::string& name) {
  std::ifstream in(test::dataPath("scans/" + name + ".txt"));
  std::map<std::string, std::string> marks;
  const std::regex line("^(\\w+)=\"([^\"]*)\"$");
  std::smatch m;
  for (std::string l; std::getline(in, l);)
    if (std::regex_match(l, m, line)) marks[m[1]] = m[2];
  return marks;
}

Vec3 vec3(const std::string& text) {
  std::istringstream in(text);
  Vec3 v;
  in >> v.x() >> v.y() >> v.z();
  return v;
}

std::vector<std::string> infoLines(const Scene& scene) {
  std::vector<std::string> lines;
  for (const Message& m : scene.messageList())
    if (m.severity == Severity::Info) lines.push_back(m.text);
  return lines;
}

// The sphere's rim, where it was cut off 2-8 mm behind the chest plane: the edges of one
// triangle, each as its triangle runs it.
std::vector<std::pair<int, int>> rimEdges(const scan::TriangleSurface& s) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : s.triangles)
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
  std::vector<std::pair<int, int>> rim;
  for (const auto& [edge, count] : directed)
    if (!directed.count({edge.second, edge.first})) rim.push_back(edge);
  return rim;
}

// A skirt hung on the sphere's lower rim (z < -20 mm), running from the rim to a ring of
// `factor` times its distance from the axis, at y = `depth` mm.
scan::TriangleSurface withSkirt(double factor, double depth) {
  scan::TriangleSurface s = scan::readSurface(test::dataPath("scans/sphere_coarse.stl"));
  std::map<int, int> ring;
  auto ringOf = [&](int v) {
    auto [it, added] = ring.try_emplace(v, static_cast<int>(s.vertices.size()));
    if (added) s.vertices.push_back(Vec3(factor * s.vertices[v].x(), depth, factor * s.vertices[v].z()));
    return it->second;
  };
  for (const auto& [a, b] : rimEdges(s))
    if (s.vertices[a].z() < -20 && s.vertices[b].z() < -20) {
      const int a2 = ringOf(a), b2 = ringOf(b);
      s.triangles.push_back({b, a, a2});
      s.triangles.push_back({b, a2, b2});
    }
  return s;
}

TEST(ScanInputChecks, AChestPlaneThatCutsThroughTheBreastIsRefusedNamingThePoint) {
  // The lower rim folds back under the breast, 15 mm behind the chest plane and 27 mm inside
  // the breast's base: the plane cuts through the breast there.
  const std::string what = failureOn(withSkirt(0.7, -15), "fold.stl", kSphereMarks);
  std::printf("%s\n", what.c_str());
  EXPECT_NE(what.find("crosses the chest plane inside the breast"), std::string::npos) << what;
  EXPECT_NE(what.find("field 'chestPoint'"), std::string::npos) << what;
  EXPECT_NE(what.find("ScannedBreast"), std::string::npos) << what;
  EXPECT_NE(what.find("15.0 mm behind"), std::string::npos) << what;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(what, m, std::regex("its point \\(([-0-9.]+), ([-0-9.]+), ([-0-9.]+)\\)")))
      << what;
  EXPECT_NEAR(std::stod(m[2]), -15.0, 1e-3);                          // the scan's coordinates and unit (mm)
  EXPECT_LT(std::hypot(std::stod(m[1]), std::stod(m[3])), 0.7 * 90);  // on the ring, inside the base
  EXPECT_LT(std::stod(m[3]), -20.0);
  // The same skirt running outwards (outside the base), or inwards but only 1.5 mm behind the
  // plane (within the tolerance of max(2 mm, 2% of the radius)): a ragged rim, not a crossing.
  EXPECT_EQ(failureOn(withSkirt(1.15, -15), "outwards.stl", kSphereMarks), "(no error)");
  EXPECT_EQ(failureOn(withSkirt(0.7, -1.5), "shallow.stl", kSphereMarks), "(no error)");
}

TEST(ScanInputChecks, VerticesRepeatedWithinTheToleranceAreMerged) {
  // A patch of the sphere round the apex (the triangles more than 40 mm in front of the chest)
  // gets its own copies of the vertices it shares with the rest, 1e-4 mm away (3.6e-7 of the
  // scan's size; the tolerance is 1e-5 of it): a seam round the patch that would look like a
  // hole. Merged, it gives the sphere's own model.
  const scan::TriangleSurface sphere = scan::readSurface(test::dataPath("scans/sphere_coarse.stl"));
  scan::TriangleSurface seam = sphere;
  auto inPatch = [&](const std::array<int, 3>& t) {
    return (sphere.vertices[t[0]] + sphere.vertices[t[1]] + sphere.vertices[t[2]]).y() / 3 > 40;
  };
  std::vector<char> outside(sphere.vertices.size(), 0);
  for (const auto& t : sphere.triangles)
    if (!inPatch(t))
      for (int v : t) outside[v] = 1;
  std::map<int, int> copy;
  for (auto& t : seam.triangles) {
    if (!inPatch(t)) continue;
    for (int& v : t) {
      if (!outside[v]) continue;  // only the vertices on the seam
      auto [it, added] = copy.try_emplace(v, static_cast<int>(seam.vertices.size()));
      if (added) seam.vertices.push_back(sphere.vertices[v] + Vec3(1e-4, -0.7e-4, 0.5e-4));
      v = it->second;
    }
  }
  ASSERT_GT(copy.size(), 20u);
  const std::string path = tempPath("seam.stl");
  scan::writeBinaryStl(path, seam.vertices, seam.triangles);
  const auto scene = scanScene(path, kSphereMarks);
  const auto reference = scanScene(test::dataPath("scans/sphere_coarse.stl"), kSphereMarks);
  std::filesystem::remove(path);
  const TetMesh &a = breastOf(*scene).mesh(), &b = breastOf(*reference).mesh();
  ASSERT_EQ(a.nodeCount(), b.nodeCount());
  EXPECT_LT((a.points - b.points).cwiseAbs().maxCoeff(), 1e-6);  // m
  bool said = false;
  for (const std::string& line : infoLines(*scene))
    if (line.find("the scan was repaired: " + std::to_string(copy.size()) +
                  " vertices merged into another within") != std::string::npos)
      said = true;
  EXPECT_TRUE(said);
  // The same seam 0.1 mm wide is not merged (3.6e-4 of the scan's size): a hole round the patch.
  for (auto& [original, copied] : copy) seam.vertices[copied] = sphere.vertices[original] + Vec3(0.1, 0, 0);
  const std::string what = failureOn(seam, "slit.stl", kSphereMarks);
  EXPECT_NE(what.find("hole"), std::string::npos) << what;
}

TEST(ScanInputChecks, AHoleSmallerThanTheRaySamplingIsNamedByItsCentreAndSize) {
  // One triangle (3 mm across) missing from the fine sphere, 45 deg up its side: between the
  // rays, that sample the skin every 1.4-2 deg (2-3 mm), but a boundary loop of its own.
  scan::TriangleSurface s = scan::readSurface(test::dataPath("scans/sphere_fine.stl"));
  const Vec3 spot = Vec3(0, -20, 0) + 90 * Vec3(0.5, 0.7071, -0.5);
  std::size_t nearest = 0;
  auto centroid = [&](std::size_t t) {
    return Vec3(
        (s.vertices[s.triangles[t][0]] + s.vertices[s.triangles[t][1]] + s.vertices[s.triangles[t][2]]) / 3);
  };
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    if ((centroid(t) - spot).norm() < (centroid(nearest) - spot).norm()) nearest = t;
  const Vec3 centre = centroid(nearest);
  double size = 0;
  for (int i : s.triangles[nearest])
    for (int j : s.triangles[nearest]) size = std::max(size, (s.vertices[i] - s.vertices[j]).norm());
  s.triangles.erase(s.triangles.begin() + static_cast<long>(nearest));
  const std::string what = failureOn(s, "pinhole.stl", kSphereMarks);
  std::printf("%s\n", what.c_str());
  EXPECT_NE(what.find("field 'file'"), std::string::npos) << what;
  EXPECT_NE(what.find("1 hole in the skin"), std::string::npos) << what;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      what, m,
      std::regex(
          "([0-9.]+) mm across, 3 edges round, its centre at \\(([-0-9.]+), ([-0-9.]+), ([-0-9.]+)\\)")))
      << what;
  EXPECT_NEAR(std::stod(m[1]), size, 0.05);
  EXPECT_LT(size, 4.0);
  EXPECT_LT((Vec3(std::stod(m[2]), std::stod(m[3]), std::stod(m[4])) - centre).norm(), 2e-3);  // mm
}

TEST(ScanInputChecks, TheRimPulledOntoTheChestPlaneIsReportedWithItsLargestGapAndPlace) {
  // The ptotic scan on the plane it was made on: its ragged edge was cut 2-8 mm behind that
  // plane, but whole triangles were kept, so here and there the edge ends a little in front
  // of it; the info line gives the largest gap and where.
  auto marks = marksOf("ptotic");
  std::string attributes;
  for (const char* key : {"nipple", "chestPoint", "chestNormal", "up"})
    attributes += std::string(key) + "=\"" + marks[key] + "\" ";
  auto scene = scanScene(test::dataPath("scans/ptotic.stl"), attributes);
  std::string line;
  for (const std::string& l : infoLines(*scene))
    if (l.find("rim ends above the chest plane") != std::string::npos) line = l;
  ASSERT_FALSE(line.empty());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      line, m,
      std::regex("by up to ([0-9.]+) mm \\(at phi = ([0-9]+) deg, \\(([-0-9.]+), ([-0-9.]+), ([-0-9.]+)\\)")))
      << line;
  const double gap = std::stod(m[1]);
  EXPECT_GT(gap, 0.5);
  EXPECT_LE(gap, 2.0);  // within the tolerance, or the scan had been refused
  // The place named (scan coordinates, mm) lies `gap` in front of the chest plane.
  const Vec3 at(std::stod(m[3]), std::stod(m[4]), std::stod(m[5]));
  EXPECT_NEAR((at - vec3(marks["chestPoint"])).dot(vec3(marks["chestNormal"]).normalized()), gap, 0.02);
  // The sphere, cut off 2-8 mm behind the plane all round: nothing to pull.
  bool reaches = false;
  for (const std::string& l : infoLines(*scanScene(test::dataPath("scans/sphere_coarse.stl"), kSphereMarks)))
    reaches = reaches || l.find("rim reaches the chest plane all round") != std::string::npos;
  EXPECT_TRUE(reaches);
}

// The chest plane fitted to six points marked on the chest around the breast (0.5 mm off the
// plane the scan was made on): within 0.5 deg and 0.5 mm of it, on each synthetic scan.
TEST(ScanInputChecks, ChestPlaneIsFittedToPointsMarkedOnTheChest) {
  for (const char* name : {"ptotic", "asymmetric", "elongated"}) {
    auto marks = marksOf(name);
    ASSERT_TRUE(marks.count("chestPoints")) << name;
    auto scene = scanScene(test::dataPath(std::string("scans/") + name + ".ply"),
                           "nipple=\"" + marks["nipple"] + "\" up=\"" + marks["up"] + "\" chestPoints=\"" +
                               marks["chestPoints"] + "\"");
    const scan::ScanFrame& frame = breastOf(*scene).frame();
    const Vec3 trueNormal = vec3(marks["chestNormal"]).normalized(), truePoint = vec3(marks["chestPoint"]);
    const double angle = std::acos(std::min(1.0, frame.axes.col(1).dot(trueNormal))) * 180 / std::numbers::pi;
    const double offset = (frame.origin - truePoint).dot(trueNormal);  // mm
    std::printf("%s: chest plane from chestPoints %.3f deg and %.3f mm from the true one\n", name, angle,
                offset);
    EXPECT_LT(angle, 0.5) << name;
    EXPECT_LT(std::abs(offset), 0.5) << name;
    bool said = false;
    for (const std::string& l : infoLines(*scene))
      said = said || l.find("fitted to the 6 chestPoints") != std::string::npos;
    EXPECT_TRUE(said) << name;
  }
}

TEST(ScanInputChecks, ChestPointsNeedThreePointsOffALineAndComeAlone) {
  const std::string file = test::dataPath("scans/ptotic.ply");
  auto marks = marksOf("ptotic");
  const std::string frame = "nipple=\"" + marks["nipple"] + "\" up=\"" + marks["up"] + "\" ";
  std::string m = scanSceneFailure(file, frame + R"(chestPoints="0 0 0 100 0 0")");
  EXPECT_NE(m.find("field 'chestPoints'"), std::string::npos) << m;
  EXPECT_NE(m.find("at least 3 points"), std::string::npos) << m;
  m = scanSceneFailure(file, frame + R"(chestPoints="0 0 0 100 0 0 0")");
  EXPECT_NE(m.find("7 numbers given"), std::string::npos) << m;
  m = scanSceneFailure(file, frame + R"(chestPoints="0 0 0 100 0 0 200 0.5 0 50 0 0.1")");
  EXPECT_NE(m.find("field 'chestPoints'"), std::string::npos) << m;
  EXPECT_NE(m.find("on one line"), std::string::npos) << m;
  m = scanSceneFailure(file, frame + "chestPoints=\"" + marks["chestPoints"] + "\" chestPoint=\"" +
                                 marks["chestPoint"] + "\"");
  EXPECT_NE(m.find("field 'chestPoints'"), std::string::npos) << m;
  EXPECT_NE(m.find("one way"), std::string::npos) << m;
  m = scanSceneFailure(file, frame + "chestPoints=\"" + marks["chestPoints"] + "\" chestNormal=\"" +
                                 marks["chestNormal"] + "\"");
  EXPECT_NE(m.find("one way"), std::string::npos) << m;
}

}  // namespace
}  // namespace sutura
