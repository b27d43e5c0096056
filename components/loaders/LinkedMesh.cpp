#include "components/loaders/LinkedMesh.h"

namespace sutura {

const TetMesh& linkedMesh(const Component& owner, const Link<MeshProvider>& link) {
  if (!link) owner.fail(link, "no mesh is linked; give e.g. mesh=\"@/box\"");
  if (const auto* provider = dynamic_cast<const Component*>(link.get())) {
    const ComponentState s = provider->state();
    if (s != ComponentState::Initialized && s != ComponentState::Ran)
      owner.fail(link, "the mesh " + provider->label() + " is not ready (" + componentStateName(s) +
                           "): it must come before " + owner.label() + " in the scene");
  }
  return link->mesh();
}

void requireSameTopology(const Component& owner, const Link<MeshProvider>& link, const TetMesh& rest) {
  const TetMesh& mesh = linkedMesh(owner, link);
  if (mesh.nodeCount() != rest.nodeCount() || mesh.tetCount() != rest.tetCount())
    owner.fail(link, "the stage's rest configuration has " + std::to_string(rest.nodeCount()) +
                         " nodes and " + std::to_string(rest.tetCount()) + " tetrahedra, the linked mesh " +
                         std::to_string(mesh.nodeCount()) + " and " + std::to_string(mesh.tetCount()) +
                         ": link the mesh the stage's MechanicalState moves");
}

}  // namespace sutura
