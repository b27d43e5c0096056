#include "components/constraints/PlaneConstraint.h"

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
}

void PlaneConstraint::addConditions(ConstraintSet& set, const TetMesh& rest) const {
  begin(set, rest);
  const Region& r = findRegion(rest, region(), "region");
  guarded("region", [&] {
    for (int n : r.nodes) set.plane(n, plane_.normal, plane_.offset, label());
  });
}

}  // namespace sutura
