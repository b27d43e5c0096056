#include "framework/mechanics/mesh/DisplacementTransfer.h"

#include <cmath>
#include <cstdio>

#include "framework/mechanics/mesh/TetLocator.h"

namespace sutura::mesh {

namespace {
// A node on a shared boundary (a box's faces at both resolutions) may come out outside by a
// rounding of its barycentric coordinates: it is on the boundary, not outside.
constexpr double kOnTheBoundary = 1e-12;
}  // namespace

Vector transferDisplacement(const TetMesh& sourceRest, const Vector& sourcePositions,
                            const TetMesh& targetRest, TransferReport& report) {
  report = TransferReport();
  report.sourceVolume = sourceRest.totalVolume();
  report.targetVolume = targetRest.totalVolume();
  const Vector displacement = sourcePositions - sourceRest.positions();
  const TetLocator locator(sourceRest);
  Vector x = targetRest.positions();
  for (int n = 0; n < targetRest.nodeCount(); ++n) {
    const TetLocation l = locator.locate(targetRest.points.col(n));
    if (l.tet < 0) continue;  // no source tetrahedra: the rest shape
    if (l.outside > kOnTheBoundary) {
      ++report.outsideNodes;
      if (l.outside > report.worstOutside) {
        report.worstOutside = l.outside;
        report.worstNode = n;
      }
    }
    for (int a = 0; a < 4; ++a)
      x.segment<3>(3 * n) += l.weights[a] * displacement.segment<3>(3 * sourceRest.tets[l.tet][a]);
  }
  return x;
}

std::string transferProblem(const TransferReport& report, const TetMesh& targetRest,
                            const std::string& sourceName, double maxOutside) {
  if (report.worstOutside <= maxOutside) return "";
  const auto x = targetRest.points.col(report.worstNode);
  char text[400];
  std::snprintf(
      text, sizeof text,
      "rest node %d at (%g, %g, %g) m lies outside the rest mesh of %s: its smallest barycentric "
      "coordinate in the nearest tetrahedron is %.3g, below -%g; are the two meshes of the same body, in "
      "the same units?",
      report.worstNode, x.x(), x.y(), x.z(), sourceName.c_str(), -report.worstOutside, maxOutside);
  return text;
}

std::string transferVolumeWarning(const TransferReport& report, const std::string& sourceName) {
  if (!(report.targetVolume > 0) || std::abs(report.sourceVolume / report.targetVolume - 1) <= 0.25)
    return "";
  char text[300];
  std::snprintf(
      text, sizeof text,
      "the rest volume of %s is %.4g m^3, this stage's %.4g m^3: is it the same body? Its solution is "
      "only a start here, but a start from another body is a poor one",
      sourceName.c_str(), report.sourceVolume, report.targetVolume);
  return text;
}

std::string transferNote(const TransferReport& report, const TetMesh& targetRest,
                         const std::string& sourceName) {
  if (report.outsideNodes == 0)
    return "guess interpolated from " + sourceName + ": every node inside its rest mesh";
  char text[300];
  std::snprintf(
      text, sizeof text,
      "guess interpolated from %s: %d of %d nodes outside its rest mesh (extrapolated), by at most %.3g of a "
      "tetrahedron",
      sourceName.c_str(), report.outsideNodes, targetRest.nodeCount(), report.worstOutside);
  return text;
}

}  // namespace sutura::mesh
