#pragma once
// <FixedConstraint>: the nodes of a region are fixed at their rest positions, or moved by
// a prescribed displacement (the paper's f = p on Γ_B; a pulled face in a validation scene).
//
//   <FixedConstraint mesh="@/breast" region="back"/>
//   <FixedConstraint mesh="@/box" region="xmax" displacement="0.01 0 0"/>
#include "components/constraints/ConstraintMapping.h"

namespace sutura {

class FixedConstraint : public ConstraintMapping {
 public:
  RequiredData<std::string> region{this, "region", "Region whose nodes are fixed (any kind)", NonEmpty()};
  Data<Vec3> displacement{this, "displacement", Vec3::Zero(),
                          "Prescribed displacement from the rest position", "m"};

  void init() override;
  void addConditions(ConstraintSet& set, const TetMesh& rest) const override;
};

}  // namespace sutura
