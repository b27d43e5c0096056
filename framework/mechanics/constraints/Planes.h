#pragma once
// Plane definitions for plane constraints: n·x = d with n a unit vector.
#include "framework/base/Types.h"

namespace sutura::constraints {

struct PlaneEquation {
  Vec3 normal = Vec3::UnitZ();  // unit
  double offset = 0;            // m: normal·x = offset
  double signedDistance(const Vec3& x) const { return normal.dot(x) - offset; }
  Vec3 project(const Vec3& x) const { return x - signedDistance(x) * normal; }
};

// Plane through `point` with normal `normal` (any non-zero length; normalised).
// Throws InputError for a zero or non-finite normal or point.
PlaneEquation planeThroughPoint(const Vec3& point, const Vec3& normal);

// Half-plane bounded by an axis, at an angle around it.
// Convention: a = axis direction (unit), r = reference direction made orthogonal to a
// (unit). The half-plane at angle φ holds axisPoint + s a + t d(φ), t >= 0, with
//     d(φ) = cos φ · r + sin φ · (a × r)
// i.e. φ turns from r towards a × r, counter-clockwise seen from the tip of a (right-hand
// rule). Its plane has the unit normal n = a × d(φ) = cos φ (a × r) − sin φ r (pointing
// towards increasing φ) and offset n·axisPoint.
// Example (docs/notation.md §1): axis y, reference −z: d(φ) = (−sin φ, 0, −cos φ) and the plane
// is x = tan(φ) z, the paper's f_x = tan(θ) f_z.
struct HalfPlane {
  PlaneEquation plane;
  Vec3 axisPoint = Vec3::Zero();
  Vec3 axis = Vec3::UnitY();       // unit
  Vec3 direction = Vec3::UnitX();  // d(φ), unit, orthogonal to axis
  // True when x lies on the half-plane's side of the axis (its projection onto the plane
  // is at t >= -tolerance).
  bool contains(const Vec3& x, double tolerance = 0) const {
    return (x - axisPoint).dot(direction) >= -tolerance;
  }
};

// Throws InputError when the axis or reference is zero/non-finite, or the reference is
// parallel to the axis, or the angle is not finite.
HalfPlane halfPlaneAtAngle(const Vec3& axisPoint, const Vec3& axisDirection, const Vec3& referenceDirection,
                           double angleDegrees);

}  // namespace sutura::constraints
