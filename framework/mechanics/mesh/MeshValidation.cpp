#include "framework/mechanics/mesh/MeshValidation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sutura::mesh {

std::optional<std::string> tetDefect(const TetMesh& mesh, int t) {
  const auto& v = mesh.tets[t];
  for (int i = 0; i < 4; ++i) {
    if (v[i] < 0 || v[i] >= mesh.nodeCount())
      return "node index " + std::to_string(v[i]) + " out of range [0, " + std::to_string(mesh.nodeCount()) +
             ")";
    for (int j = 0; j < i; ++j)
      if (v[i] == v[j]) return "node " + std::to_string(v[i]) + " appears twice";
  }
  const double vol = mesh.tetVolume(t);
  double longest = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      longest = std::max(longest, (mesh.points.col(v[i]) - mesh.points.col(v[j])).norm());
  std::ostringstream s;
  s.precision(6);
  if (!std::isfinite(vol)) return std::string("non-finite volume");
  const double shape = longest > 0 ? 6.0 * std::abs(vol) / (longest * longest * longest) : 0.0;
  if (shape <= kDegenerateShapeTolerance) {
    s << "degenerate (volume " << vol << " m^3, flat or collapsed)";
    return s.str();
  }
  if (vol < 0) {
    s << "inverted (volume " << vol << " m^3: its node order is negatively oriented)";
    return s.str();
  }
  return std::nullopt;
}

}  // namespace sutura::mesh
