#include "framework/mechanics/constraints/CurveParametrisation.h"

#include <algorithm>
#include <unordered_set>

#include "framework/base/Error.h"
#include "framework/mechanics/mesh/CurveChains.h"

namespace sutura::constraints {

void CurveParametrisation::locate(double s, int& edge, double& t) const {
  const int segments = static_cast<int>(arc.size()) - 1;
  s = std::clamp(s, 0.0, length());
  // First edge whose end is at or beyond s, skipping zero-length edges.
  int i = static_cast<int>(std::lower_bound(arc.begin() + 1, arc.end(), s) - arc.begin()) - 1;
  i = std::clamp(i, 0, segments - 1);
  while (i < segments - 1 && arc[i + 1] - arc[i] <= 0) ++i;
  while (i > 0 && arc[i + 1] - arc[i] <= 0) --i;
  const double len = arc[i + 1] - arc[i];
  edge = i;
  t = len > 0 ? std::clamp((s - arc[i]) / len, 0.0, 1.0) : 0.0;
}

CurveParametrisation parametriseChain(const std::vector<int>& chain, const Eigen::Matrix3Xd& points,
                                      const Vec3& start, const std::string& curveName) {
  if (chain.size() < 2)
    throw MeshError("curve '" + curveName + "' has " + std::to_string(chain.size()) +
                    " node(s); at least 2 needed");
  std::unordered_set<int> seen;
  for (int n : chain) {
    if (n < 0 || n >= points.cols())
      throw MeshError("curve '" + curveName + "' refers to node " + std::to_string(n) + " out of range");
    if (!seen.insert(n).second)
      throw MeshError("curve '" + curveName + "' visits node " + std::to_string(n) +
                      " twice (closed or self-crossing chain)");
  }
  CurveParametrisation c;
  c.nodes = chain;
  const double dFirst = (points.col(chain.front()) - start).norm();
  const double dLast = (points.col(chain.back()) - start).norm();
  if (dLast < dFirst) std::reverse(c.nodes.begin(), c.nodes.end());
  c.arc.assign(c.nodes.size(), 0.0);
  for (size_t i = 1; i < c.nodes.size(); ++i)
    c.arc[i] = c.arc[i - 1] + (points.col(c.nodes[i]) - points.col(c.nodes[i - 1])).norm();
  if (!(c.length() > 0)) throw MeshError("curve '" + curveName + "' has zero length");
  return c;
}

CurveParametrisation parametriseCurve(const TetMesh& mesh, const std::string& region, const Vec3& start) {
  const Region& r = mesh.region(region);
  if (r.kind != RegionKind::Curve)
    throw MeshError("region '" + region + "' is a " + regionKindName(r.kind) + " region; a curve is needed");
  const mesh::CurveChain chain = mesh::singleChain(r);
  if (chain.closed)
    throw MeshError("curve '" + region + "' is closed; an open chain with two ends is needed");
  return parametriseChain(chain.nodes, mesh.points, start, region);
}

}  // namespace sutura::constraints
