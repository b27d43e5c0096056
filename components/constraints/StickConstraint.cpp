#include "components/constraints/StickConstraint.h"

#include <algorithm>
#include <sstream>

#include "framework/mechanics/constraints/StickMap.h"
#include "framework/mechanics/mesh/RegionChecks.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    StickConstraint, "StickConstraint", "constraint",
    "Nodes of a region keep their barycentric positions in the triangles or edges of another");

void StickConstraint::init() {
  if (slave() == master()) fail(master, "the slave and master regions must differ");
  const TetMesh& m = linkedMesh();
  findRegion(m, slave(), "slave");
  findRegion(m, master(), "master", {RegionKind::Surface, RegionKind::Curve});
  if (!allowInteriorFaces())
    for (const auto* field : {&slave, &master})
      guarded(field->name(), [&] {
        mesh::requireBoundarySurface(m, (*field)(), label(), field->name(), allowInteriorFaces.name());
      });
}

std::vector<constraints::FollowPoint> StickConstraint::followPoints(const TetMesh& rest) const {
  const Region& s = findRegion(rest, slave(), "slave");
  const Region& m = findRegion(rest, master(), "master", {RegionKind::Surface, RegionKind::Curve});
  const bool surface = m.kind == RegionKind::Surface;
  if (surface ? m.triangles.empty() : m.edges.empty())
    fail(master, "region '" + master() + "' has no " + (surface ? "triangles" : "edges"));
  std::vector<constraints::FollowPoint> follows =
      surface ? constraints::stickToTriangles(s.nodes, m.triangles, rest.points)
              : constraints::stickToEdges(s.nodes, m.edges, rest.points);
  for (const auto& f : follows) {
    double longest = 0;
    const int* element = surface ? m.triangles[f.element].data() : m.edges[f.element].data();
    const int k = surface ? 3 : 2;
    for (int i = 0; i < k; ++i)
      for (int j = i + 1; j < k; ++j)
        longest = std::max(longest, (rest.points.col(element[i]) - rest.points.col(element[j])).norm());
    if (f.distance > maxGap() * longest) {
      std::ostringstream msg;
      msg.precision(6);
      msg << "node " << f.node << " of '" << slave() << "' (rest position " << rest.points(0, f.node) << ", "
          << rest.points(1, f.node) << ", " << rest.points(2, f.node) << ") is " << f.distance
          << " m from the nearest " << (surface ? "triangle" : "edge") << " of '" << master()
          << "', more than maxGap = " << maxGap() << " times its longest edge (" << longest << " m)";
      fail(slave, msg.str());
    }
  }
  return follows;
}

void StickConstraint::addConditions(ConstraintSet& set, const TetMesh& rest) const {
  begin(set, rest);
  const auto follows = followPoints(rest);
  if (follows.empty())
    warn("every node of '" + slave() + "' is a node of '" + master() + "': the constraint does nothing");
  guarded("slave", [&] {
    for (const auto& f : follows) set.follow(f.node, f.masterNodes(), f.masterWeights(), label());
  });
}

}  // namespace sutura
