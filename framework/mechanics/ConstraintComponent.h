#pragma once
// Implemented by constraint-mapping components: each declares its conditions on node
// positions; ConstraintSet composes them into the affine map x = P X + c.
#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

class ConstraintComponent {
 public:
  virtual ~ConstraintComponent() = default;
  // `rest` is the stage's rest configuration (barycentric data is computed on it).
  virtual void addConditions(ConstraintSet& set, const TetMesh& rest) const = 0;
};

}  // namespace sutura
