#include "components/forcefields/ChassaignacLayerForceField.h"

#include "components/forcefields/ForceFieldRegions.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    ChassaignacLayerForceField, "ChassaignacLayer", "forcefield",
    "Retro-mammary sliding layer on a surface region: the paper's J4 with a smoothed norm");

void ChassaignacLayerForceField::init() {
  const TetMesh& m = linkedMesh();
  guarded([&] { return selectTriangles(m, region(), "ChassaignacLayer"); });
}

std::unique_ptr<EnergyTerm> ChassaignacLayerForceField::makeTerm(const TetMesh& rest) const {
  checkRest(rest);
  return guarded([&] { return std::make_unique<ChassaignacTerm>(rest, region(), coefficient(), epsilon()); });
}

}  // namespace sutura
