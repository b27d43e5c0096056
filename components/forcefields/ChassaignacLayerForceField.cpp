#include "components/forcefields/ChassaignacLayerForceField.h"

#include "components/forcefields/ForceFieldRegions.h"
#include "framework/mechanics/mesh/RegionChecks.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    ChassaignacLayerForceField, "ChassaignacLayer", "forcefield",
    "Retro-mammary sliding layer on a surface region: the paper's J4 with a smoothed norm");

void ChassaignacLayerForceField::init() {
  const TetMesh& m = linkedMesh();
  guarded([&] { return selectTriangles(m, region(), "ChassaignacLayer"); });
  if (!allowInteriorFaces())
    guarded([&] {
      mesh::requireBoundarySurface(m, region(), "ChassaignacLayer", "region", allowInteriorFaces.name());
    });
}

std::unique_ptr<EnergyTerm> ChassaignacLayerForceField::makeTerm(const TetMesh& rest) const {
  checkRest(rest);
  return guarded([&] { return std::make_unique<ChassaignacTerm>(rest, region(), coefficient(), epsilon()); });
}

}  // namespace sutura
