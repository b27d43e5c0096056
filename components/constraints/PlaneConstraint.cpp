#include "components/constraints/PlaneConstraint.h"

#include <cmath>
#include <cstdio>

#include "framework/mechanics/mesh/RegionChecks.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    PlaneConstraint, "PlaneConstraint", "constraint",
    "Keeps the nodes of a region on a plane (point and normal, or angle around an axis), sliding");

void PlaneConstraint::init() {
  findRegion(linkedMesh(), region(), "region");
  const bool byNormal = normal.isSet() || point.isSet();
  const bool byAngle = angle.isSet() || axisPoint.isSet() || axis.isSet() || reference.isSet();
  if (byNormal && byAngle)
    fail(angle.isSet()       ? "angle"
         : axis.isSet()      ? "axis"
         : axisPoint.isSet() ? "axisPoint"
                             : "reference",
         "give the plane either by point and normal or by angle (with axisPoint, axis, reference), not both");
  if (byAngle && !angle.isSet()) fail("angle", "axisPoint, axis and reference need an angle");
  if (!byNormal && !byAngle) fail("normal", "give the plane: point and normal, or angle around an axis");
  if (byNormal) {
    if (!(normal().norm() > 0)) fail(normal, "the normal must not be zero");
    plane_ = guarded("normal", [&] { return constraints::planeThroughPoint(point(), normal()); });
  } else {
    plane_ = guarded("axis", [&] {
               return constraints::halfPlaneAtAngle(axisPoint(), axis(), reference(), angle());
             }).plane;
  }
  // A region that lies nearly, but not exactly, on its plane is most likely a mesh whose
  // face should be on it (a base on y = 0, a cut face on its plane) and is not: warn.
  // Far from the plane, the constraint is meant to move the nodes (a cut face pressed
  // onto the suture plane).
  const TetMesh& m = linkedMesh();
  const Region& r = findRegion(m, region(), "region");
  restDistance_ = mesh::largestPlaneDistance(m, r, plane_.normal, plane_.offset);
  if (!r.nodes.empty()) {
    Vec3 lo = m.points.col(r.nodes[0]), hi = lo;
    for (int n : r.nodes) {
      lo = lo.cwiseMin(m.points.col(n));
      hi = hi.cwiseMax(m.points.col(n));
    }
    regionSize_ = (hi - lo).norm();
  }
  if (restDistance_ > 1e-9 * regionSize_ && restDistance_ < 0.05 * regionSize_) {
    char line[240];
    std::snprintf(
        line, sizeof line,
        "the rest nodes of region '%s' are up to %.3g m from the plane (%.2g%% of the region's size): "
        "is the region meant to lie on it?",
        region().c_str(), restDistance_, 100 * restDistance_ / regionSize_);
    warn(line);
  }
}

std::vector<std::string> PlaneConstraint::summary() const {
  char line[160];
  std::snprintf(line, sizeof line, "rest nodes of '%s' up to %.3g m from the plane (region size %.3g m)",
                region().c_str(), restDistance_, regionSize_);
  return {line};
}

void PlaneConstraint::addConditions(ConstraintSet& set, const TetMesh& rest) const {
  begin(set, rest);
  const Region& r = findRegion(rest, region(), "region");
  guarded("region", [&] {
    for (int n : r.nodes) set.plane(n, plane_.normal, plane_.offset, label());
  });
}

void PlaneConstraint::addConditionsAt(ConstraintSet& set, const TetMesh& rest, double t) const {
  const bool byAngle = angle.isSet();
  if (!byAngle || t >= 1) return addConditions(set, rest);
  begin(set, rest);
  const Region& r = findRegion(rest, region(), "region");
  guarded("region", [&] {
    const auto final = constraints::halfPlaneAtAngle(axisPoint(), axis(), reference(), angle());
    const Vec3 a = final.axis, ref = (final.direction * std::cos(angle() * M_PI / 180) -
                                      a.cross(final.direction) * std::sin(angle() * M_PI / 180));
    for (int n : r.nodes) {
      const Vec3 q = rest.points.col(n) - axisPoint();
      const double c = q.dot(ref), s = q.dot(a.cross(ref));
      if (std::hypot(c, s) <= 1e-12 * (1 + q.norm())) {  // on the axis: on every half-plane
        set.plane(n, final.plane.normal, final.plane.offset, label());
        continue;
      }
      const double from = std::atan2(s, c) * 180 / M_PI;
      const double turn = std::remainder(angle() - from, 360.0);
      const auto p = constraints::halfPlaneAtAngle(axisPoint(), axis(), reference(), from + t * turn).plane;
      set.plane(n, p.normal, p.offset, label());
    }
  });
}

}  // namespace sutura
