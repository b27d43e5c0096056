#pragma once
// <StickConstraint>: the paper's stick condition (§5.1). Each node of the slave region
// keeps its barycentric position in the master triangle (master: a surface) or edge
// (master: a curve) that holds it in the stage's rest configuration (for the gravity
// stage: the sutured shape); a node just outside every element takes the nearest one
// (StickMap.h). A slave node farther than maxGap × (longest edge of its nearest element)
// from the master is an error: it is not "just outside".
//
//   <StickConstraint mesh="@/breast" slave="faceRight" master="faceLeft"/>
//   <StickConstraint mesh="@/breast" slave="sutureRight" master="sutureLeft"/>
#include "components/constraints/ConstraintMapping.h"
#include "framework/mechanics/constraints/FollowPoint.h"

namespace sutura {

class StickConstraint : public ConstraintMapping {
 public:
  RequiredData<std::string> slave{
      this, "slave", "Region whose nodes stick to the master (surface, curve or points)", NonEmpty()};
  RequiredData<std::string> master{this, "master",
                                   "Surface region (triangles) or curve region (edges) stuck to", NonEmpty()};
  Data<double> maxGap{
      this,
      "maxGap",
      0.5,
      "Largest distance from a slave node to the master, relative to the longest edge of the nearest "
      "master element",
      "",
      NonNegative()};
  Data<bool> allowInteriorFaces{this, "allowInteriorFaces", false,
                                "Accept surface regions with triangles inside the body (by default slave and "
                                "master surfaces must be boundary faces of the volume mesh)"};

  void init() override;
  void addConditions(ConstraintSet& set, const TetMesh& rest) const override;
  std::vector<constraints::FollowPoint> followPoints(const TetMesh& rest) const;
};

}  // namespace sutura
