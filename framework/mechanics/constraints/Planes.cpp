#include "framework/mechanics/constraints/Planes.h"

#include <cmath>
#include <numbers>

#include "framework/base/Error.h"

namespace sutura::constraints {

PlaneEquation planeThroughPoint(const Vec3& point, const Vec3& normal) {
  if (!point.allFinite() || !normal.allFinite()) throw InputError("plane point and normal must be finite");
  const double len = normal.norm();
  if (!(len > 1e-300)) throw InputError("plane normal must not be zero");
  PlaneEquation p;
  p.normal = normal / len;
  p.offset = p.normal.dot(point);
  return p;
}

HalfPlane halfPlaneAtAngle(const Vec3& axisPoint, const Vec3& axisDirection, const Vec3& referenceDirection,
                           double angleDegrees) {
  if (!axisPoint.allFinite() || !axisDirection.allFinite() || !referenceDirection.allFinite() ||
      !std::isfinite(angleDegrees))
    throw InputError("half-plane axis, reference direction and angle must be finite");
  if (!(axisDirection.norm() > 1e-300)) throw InputError("half-plane axis direction must not be zero");
  const Vec3 a = axisDirection.normalized();
  const Vec3 rRaw = referenceDirection - a.dot(referenceDirection) * a;
  if (!(rRaw.norm() > 1e-9 * referenceDirection.norm()) || !(referenceDirection.norm() > 1e-300))
    throw InputError("half-plane reference direction must not be zero or parallel to the axis");
  const Vec3 r = rRaw.normalized();
  const double phi = angleDegrees * std::numbers::pi / 180.0;
  HalfPlane h;
  h.axisPoint = axisPoint;
  h.axis = a;
  h.direction = std::cos(phi) * r + std::sin(phi) * a.cross(r);
  h.direction.normalize();
  h.plane.normal = a.cross(h.direction).normalized();
  h.plane.offset = h.plane.normal.dot(axisPoint);
  return h;
}

}  // namespace sutura::constraints
