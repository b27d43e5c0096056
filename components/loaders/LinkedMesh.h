#pragma once
// The mesh behind a component's `mesh` link, checked to be usable: linked, and its
// provider already initialized (a provider must come before its users in the scene,
// since init() runs in document order). Errors name the linking component's field.
#include "framework/core/Component.h"
#include "framework/mechanics/MeshProvider.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

const TetMesh& linkedMesh(const Component& owner, const Link<MeshProvider>& link);

// Checks that the stage's rest configuration `rest` has the topology of the linked mesh
// (same node count): a force field or constraint meant for one mesh must not silently act
// on another stage's mesh.
void requireSameTopology(const Component& owner, const Link<MeshProvider>& link, const TetMesh& rest);

}  // namespace sutura
