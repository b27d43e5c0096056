#pragma once
// <PlaneConstraint>: the nodes of a region stay on a plane, sliding in it (2 unknowns
// each; two planes on one node leave the line where they meet). The plane is given by a
// point and a normal, or as the half-plane at an angle around an axis
// (framework/mechanics/constraints/Planes.h): by default the axis is the y axis through
// the origin and the angle φ is measured from −z (docs/notation.md §1), so angle="θ" is the
// paper's suture plane f_x = tan θ f_z.
//
//   <PlaneConstraint mesh="@/breast" region="back" point="0 0 0" normal="0 1 0"/>   trunk plane y = 0
//   <PlaneConstraint mesh="@/breast" region="cutFaces" angle="7.5"/>               suture plane Π_θ
#include "components/constraints/ConstraintMapping.h"
#include "framework/mechanics/Continuation.h"
#include "framework/mechanics/constraints/Planes.h"

namespace sutura {

// In a stage closed by continuation (Continuation.h), a plane given by angle turns with it:
// at parameter t each node's half-plane is at φ_n + t (angle − φ_n), φ_n the node's own
// angle in the rest shape (a cut face at its open angle is turned onto the suture plane);
// a plane given by point and normal stays.
class PlaneConstraint : public ConstraintMapping, public ContinuableConstraint {
 public:
  RequiredData<std::string> region{this, "region", "Region whose nodes slide on the plane (any kind)",
                                   NonEmpty()};
  Data<Vec3> point{this, "point", Vec3::Zero(), "A point of the plane (with normal)", "m"};
  Data<Vec3> normal{this, "normal", Vec3::UnitY(), "Normal of the plane (any length; give it, or angle)"};
  Data<double> angle{
      this, "angle", 0.0,
      "Angle φ of the half-plane around the axis, from the reference direction (give it, or normal)", "deg"};
  Data<Vec3> axisPoint{this, "axisPoint", Vec3::Zero(), "A point of the axis (with angle)", "m"};
  Data<Vec3> axis{this, "axis", Vec3::UnitY(),
                  "Direction of the axis (with angle); φ turns counter-clockwise seen from its tip"};
  Data<Vec3> reference{this, "reference", Vec3(0.0, 0.0, -1.0),
                       "Direction where φ = 0 (with angle; made orthogonal to the axis)"};

  void init() override;
  // The largest distance of the region's nodes from the plane on the linked mesh.
  std::vector<std::string> summary() const override;
  void addConditions(ConstraintSet& set, const TetMesh& rest) const override;
  void addConditionsAt(ConstraintSet& set, const TetMesh& rest, double t) const override;
  // The plane in use (valid after init()).
  const constraints::PlaneEquation& plane() const { return plane_; }

 private:
  constraints::PlaneEquation plane_;
  double restDistance_ = 0;  // m, largest distance of the region's rest nodes from the plane
  double regionSize_ = 0;    // m, diagonal of the region's bounding box
};

}  // namespace sutura
