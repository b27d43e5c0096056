#pragma once
// What the force-field components share: the `mesh` link and the rest-shape check. A
// force-field component validates its fields and resolves its region once, in init()
// (ForceFieldRegions.h), and hands checked values to its energy term, which only asserts.
#include <memory>
#include <utility>

#include "framework/core/Component.h"
#include "framework/mechanics/EnergyComponent.h"
#include "framework/mechanics/MeshProvider.h"

namespace sutura {

class ForceFieldComponent : public Component, public EnergyComponent {
 public:
  RequiredLink<MeshProvider> mesh{this, "mesh",
                                  "Mesh the energy acts on (its regions name where), e.g. @/breast"};

 protected:
  // The linked mesh, ready to read (fails when it is not).
  const TetMesh& linkedMesh() const;
  // makeTerm's checks on the stage's rest configuration.
  void checkRest(const TetMesh& rest) const;
};

// Constraint "strictly between lo and hi" for parameters such as Poisson's ratio.
Constraint OpenInterval(double lo, double hi);
// Constraint "lo < v <= hi".
Constraint HalfOpenInterval(double lo, double hi);

}  // namespace sutura
