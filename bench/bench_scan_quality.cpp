// Mesh quality of the lattice on a scan against the same lattice on the paper's sphere: the
// extremes and the 1st/50th percentiles of each tetrahedron's smallest dihedral angle and of
// its radius ratio (3 inradius / circumradius: 1 regular, 0 flat), and the count of
// tetrahedra below 10 deg. `bench_scan_quality [scan [resolution...]]` (default: the ptotic
// scan with the marks and incisions of scenes/reduction_from_scan.xml, resolutions 6 and 24).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "components/breast/BreastMeshGenerator.h"
#include "components/scan/ScannedBreast.h"
#include "framework/core/SceneLoader.h"

using namespace sutura;

namespace {

struct TetShape {
  double minDihedral, radiusRatio;
};

TetShape shapeOf(const TetMesh& m, int t) {
  const auto& k = m.tets[t];
  Vec3 p[4];
  for (int i = 0; i < 4; ++i) p[i] = m.points.col(k[i]);
  // Face normals (outward up to sign) and areas.
  const int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  Vec3 n[4];
  double area = 0;
  for (int f = 0; f < 4; ++f) {
    n[f] = (p[face[f][1]] - p[face[f][0]]).cross(p[face[f][2]] - p[face[f][0]]);
    area += 0.5 * n[f].norm();
    n[f].normalize();
  }
  double minAngle = 180;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      minAngle =
          std::min(minAngle, 180 - std::acos(std::clamp(n[a].dot(n[b]), -1.0, 1.0)) * 180 / std::numbers::pi);
  const Vec3 a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
  const double volume = std::abs(a.dot(b.cross(c))) / 6;
  const double inradius = 3 * volume / area;
  const Vec3 centre =
      (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b)) /
      (2 * a.dot(b.cross(c)));
  return {minAngle, 3 * inradius / centre.norm()};
}

void report(const char* what, const TetMesh& m) {
  std::vector<double> angle, ratio;
  for (int t = 0; t < m.tetCount(); ++t) {
    const TetShape s = shapeOf(m, t);
    angle.push_back(s.minDihedral);
    ratio.push_back(s.radiusRatio);
  }
  std::sort(angle.begin(), angle.end());
  std::sort(ratio.begin(), ratio.end());
  const auto pct = [](const std::vector<double>& v, double q) {
    return v[static_cast<size_t>(q * (v.size() - 1))];
  };
  const long below10 = std::count_if(angle.begin(), angle.end(), [](double x) { return x < 10; });
  const MeshQuality q = m.quality();
  Vec3 worst = Vec3::Zero();
  for (int v : m.tets[q.minDihedralTet]) worst += m.points.col(v) / 4;
  std::printf(
      "  %-7s %7d tets: min dihedral %5.1f deg (1%% %5.1f, median %5.1f; %ld below 10 deg), "
      "radius ratio min %.3f (1%% %.3f, median %.3f); the flattest at (%.0f, %.0f, %.0f) mm\n",
      what, m.tetCount(), angle.front(), pct(angle, 0.01), pct(angle, 0.5), below10, ratio.front(),
      pct(ratio, 0.01), pct(ratio, 0.5), worst.x() * 1e3, worst.y() * 1e3, worst.z() * 1e3);
}

}  // namespace

int main(int argc, char** argv) {
  std::string file = argc > 1 ? argv[1] : std::string(SUTURA_SOURCE_DIR) + "/tests/data/scans/ptotic.ply";
  std::vector<int> resolutions;
  for (int a = 2; a < argc; ++a) resolutions.push_back(std::stoi(argv[a]));
  if (resolutions.empty()) resolutions = {6, 24};
  const std::string marks =
      R"(nipple="88.5575 35.7867 879.7826" chestPoint="120.0000 -40.0000 900.0000" chestNormal="-0.4912 0.8653 0.1000" up="-0.2454 -0.2476 0.9373")";
  for (int res : resolutions) {
    std::printf("resolution %d\n", res);
    auto scene = loadSceneFromString(
        "<Scene><ScannedBreast name=\"breast\" file=\"" + file + "\" scale=\"0.001\" " + marks +
        " alphaL=\"30\" alphaR=\"30\" rearAngleLeft=\"30\" rearAngleRight=\"30\" rearInnerRadius=\"0\" resolution=\"" +
        std::to_string(res) + "\"/></Scene>");
    scene->linkAndInit();
    const auto* breast = dynamic_cast<ScannedBreast*>(scene->components().front());
    report("scan", breast->mesh());
    breast::BreastShape sphere = breast->shape();
    sphere.skinRadius = nullptr;  // the same lattice on the paper's sphere
    sphere.radius = 0.09;
    sphere.truncation = 0.02;
    report("sphere", breast::generateBreastMesh(sphere));
  }
  return 0;
}
