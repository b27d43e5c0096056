#pragma once
// What the constraint components share: the `mesh` link, the `priority` that resolves
// conflicts with other constraints (ConstraintSet.h for the rules), region look-ups on the
// stage's rest configuration, and the translation of lower-level input errors into errors
// of the component (scene file:line, path, field).
#include <string>
#include <vector>

#include "framework/core/Component.h"
#include "framework/mechanics/ConstraintComponent.h"
#include "framework/mechanics/MeshProvider.h"

namespace sutura {

class ConstraintMapping : public Component, public ConstraintComponent {
 public:
  RequiredLink<MeshProvider> mesh{this, "mesh", "Mesh whose regions the constraint names, e.g. @/breast"};
  Data<int> priority{
      this, "priority", 0,
      "Precedence where this constraint conflicts with another on a node: the higher wins; equal "
      "priorities that conflict are an error"};

 protected:
  const TetMesh& linkedMesh() const;
  // Checks `rest` against the linked mesh and records this component's priority in `set`.
  void begin(ConstraintSet& set, const TetMesh& rest) const;
  // The region `name` (field `field`), of one of `kinds` (empty: any kind); errors list the
  // mesh's regions.
  const Region& findRegion(const TetMesh& mesh, const std::string& name, const std::string& field,
                           std::vector<RegionKind> kinds = {}) const;
  template <class F>
  auto guarded(const std::string& field, F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (const InputError& e) {
      rethrowAsOwn(e, field);
    }
  }
  [[noreturn]] void rethrowAsOwn(const InputError& e, const std::string& field) const;
};

}  // namespace sutura
