#pragma once
// What the force-field components share: the `mesh` link, and the translation of the
// energy terms' input errors (which name the term and the parameter) into errors of the
// component (scene file:line, component path, field).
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
  // Runs `build` (which constructs an energy term) and rethrows its InputError/MeshError
  // as an error of this component.
  template <class Build>
  auto guarded(Build&& build) const -> decltype(build()) {
    try {
      return build();
    } catch (const InputError& e) {
      rethrowAsOwn(e);
    }
  }
  [[noreturn]] void rethrowAsOwn(const InputError& e) const;
  // makeTerm's checks on the stage's rest configuration.
  void checkRest(const TetMesh& rest) const;
};

// Constraint "strictly between lo and hi" for parameters such as Poisson's ratio.
Constraint OpenInterval(double lo, double hi);
// Constraint "lo < v <= hi".
Constraint HalfOpenInterval(double lo, double hi);

}  // namespace sutura
