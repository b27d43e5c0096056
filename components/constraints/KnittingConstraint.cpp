#include "components/constraints/KnittingConstraint.h"

#include "framework/mechanics/constraints/CurveParametrisation.h"
#include "framework/mechanics/constraints/KnittingMap.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    KnittingConstraint, "KnittingConstraint", "constraint",
    "Suture: nodes of a slave curve follow the master curve at the same relative arc length");

void KnittingConstraint::init() {
  if (start.isSet() == !startRegion().empty())
    fail(start.isSet() ? "startRegion" : "start",
         "give the start point either as start or as startRegion (one of them)");
  if (slave() == master()) fail(master, "the slave and master curves must differ");
  const TetMesh& m = linkedMesh();
  findRegion(m, slave(), "slave", {RegionKind::Curve});
  findRegion(m, master(), "master", {RegionKind::Curve});
  followPoints(m);  // the curves must be open chains that can be knitted
}

Vec3 KnittingConstraint::startPoint(const TetMesh& rest) const {
  if (start.isSet()) return start();
  const Region& r = findRegion(rest, startRegion(), "startRegion");
  Vec3 sum = Vec3::Zero();
  for (int n : r.nodes) sum += rest.points.col(n);
  return sum / static_cast<double>(r.nodes.size());
}

std::vector<constraints::FollowPoint> KnittingConstraint::followPoints(const TetMesh& rest) const {
  const Vec3 a = startPoint(rest);
  const auto s = guarded("slave", [&] { return constraints::parametriseCurve(rest, slave(), a); });
  const auto m = guarded("master", [&] { return constraints::parametriseCurve(rest, master(), a); });
  return guarded("slave", [&] { return constraints::knittingMap(s, m, rest.points); });
}

void KnittingConstraint::addConditions(ConstraintSet& set, const TetMesh& rest) const {
  begin(set, rest);
  const auto follows = followPoints(rest);
  guarded("slave", [&] {
    for (const auto& f : follows) set.follow(f.node, f.masterNodes(), f.masterWeights(), label());
  });
}

void KnittingConstraint::addConditionsAt(ConstraintSet& set, const TetMesh& rest, double t) const {
  if (t >= 1) return addConditions(set, rest);
  begin(set, rest);
}

}  // namespace sutura
