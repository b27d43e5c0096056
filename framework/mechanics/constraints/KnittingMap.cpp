#include "framework/mechanics/constraints/KnittingMap.h"

#include <string>

#include "framework/base/Error.h"

namespace sutura::constraints {

std::vector<FollowPoint> knittingMap(const CurveParametrisation& slave, const CurveParametrisation& master,
                                     const Eigen::Matrix3Xd& points) {
  std::vector<FollowPoint> out;
  const size_t ns = slave.nodes.size();
  out.reserve(ns);
  for (size_t i = 0; i < ns; ++i) {
    FollowPoint f;
    f.node = slave.nodes[i];
    if (i == 0 || i + 1 == ns) {  // ends map to ends exactly, whatever the round-off in r
      f.count = 1;
      f.masters[0] = i == 0 ? master.nodes.front() : master.nodes.back();
      f.weights[0] = 1.0;
      f.element = i == 0 ? 0 : static_cast<int>(master.nodes.size()) - 2;
    } else {
      int edge = 0;
      double t = 0;
      master.locate(slave.relative(i) * master.length(), edge, t);
      f.count = 2;
      f.element = edge;
      f.masters = {master.nodes[edge], master.nodes[edge + 1], -1};
      f.weights = {1.0 - t, t, 0.0};
    }
    Vec3 p = Vec3::Zero();
    bool self = false;
    for (int j = 0; j < f.count; ++j) {
      p += f.weights[j] * points.col(f.masters[j]);
      if (f.masters[j] == f.node && f.weights[j] == 1.0) self = true;
    }
    if (self) continue;
    // A slave node on its own master edge would follow itself: the curves share an
    // inner node, which a knitting description must not do.
    for (int j = 0; j < f.count; ++j)
      if (f.masters[j] == f.node)
        throw MeshError(
            "knitting: slave node " + std::to_string(f.node) +
            " is also a node of the master curve away from the start; the curves may share only ends");
    f.distance = (points.col(f.node) - p).norm();
    out.push_back(f);
  }
  return out;
}

}  // namespace sutura::constraints
