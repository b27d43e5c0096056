#include "components/constraints/FixedConstraint.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    FixedConstraint, "FixedConstraint", "constraint",
    "Fixes the nodes of a region at their rest positions, or at a prescribed displacement");

void FixedConstraint::init() { findRegion(linkedMesh(), region(), "region"); }

void FixedConstraint::addConditions(ConstraintSet& set, const TetMesh& rest) const {
  begin(set, rest);
  const Region& r = findRegion(rest, region(), "region");
  guarded("region", [&] {
    for (int n : r.nodes) set.fix(n, rest.points.col(n) + displacement(), label());
  });
}

}  // namespace sutura
