#pragma once
// <KnittingConstraint>: the paper's suturing condition (§3.2, §6.1). Each node of the
// slave curve follows the point of the master curve at the same relative arc length from
// the start point: f_n = λα f_α + λβ f_β, barycentric on a master edge, computed once on
// the stage's rest configuration (KnittingMap.h). The curves may have different node
// counts; each is measured from its end nearer to the start point.
//
//   <KnittingConstraint mesh="@/breast" slave="sutureRight" master="sutureLeft" start="0 0.05 0"/>
//   <KnittingConstraint mesh="@/breast" slave="sutureRight" master="sutureLeft" startRegion="apex"/>
#include "components/constraints/ConstraintMapping.h"
#include "framework/mechanics/Continuation.h"
#include "framework/mechanics/constraints/FollowPoint.h"

namespace sutura {

// In a stage closed by continuation (Continuation.h) the knitting holds in the last step
// only (t = 1): before it, the curves lie on cut faces that are still apart.
class KnittingConstraint : public ConstraintMapping, public ContinuableConstraint {
 public:
  RequiredData<std::string> slave{this, "slave", "Curve region whose nodes follow the master curve",
                                  NonEmpty()};
  RequiredData<std::string> master{this, "master", "Curve region followed", NonEmpty()};
  Data<Vec3> start{this, "start", Vec3::Zero(),
                   "Start point of the arc lengths (the paper's A); give it or startRegion", "m"};
  Data<std::string> startRegion{
      this, "startRegion", "",
      "Region whose node (the mean of its nodes, at rest) is the start point; give it or start"};

  void init() override;
  void addConditions(ConstraintSet& set, const TetMesh& rest) const override;
  void addConditionsAt(ConstraintSet& set, const TetMesh& rest, double t) const override;
  // The follow points on configuration `rest` (for reports and tests).
  std::vector<constraints::FollowPoint> followPoints(const TetMesh& rest) const;

 private:
  Vec3 startPoint(const TetMesh& rest) const;
};

}  // namespace sutura
