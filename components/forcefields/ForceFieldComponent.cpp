#include "components/forcefields/ForceFieldComponent.h"

#include "components/loaders/LinkedMesh.h"

namespace sutura {

const TetMesh& ForceFieldComponent::linkedMesh() const { return sutura::linkedMesh(*this, mesh); }

void ForceFieldComponent::checkRest(const TetMesh& rest) const { requireSameTopology(*this, mesh, rest); }

Constraint OpenInterval(double lo, double hi) {
  Constraint c = InRange(lo, hi);
  c.minExclusive = c.maxExclusive = true;
  return c;
}

Constraint HalfOpenInterval(double lo, double hi) {
  Constraint c = InRange(lo, hi);
  c.minExclusive = true;
  return c;
}

}  // namespace sutura
