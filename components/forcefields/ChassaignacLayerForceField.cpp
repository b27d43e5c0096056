#include "components/forcefields/ChassaignacLayerForceField.h"

#include "components/forcefields/ForceFieldRegions.h"
#include "framework/mechanics/mesh/RegionChecks.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    ChassaignacLayerForceField, "ChassaignacLayer", "forcefield",
    "Retro-mammary sliding layer on a surface region: the paper's J4 with a smoothed norm");

void ChassaignacLayerForceField::init() {
  triangles_ = selectTriangles(*this, linkedMesh(), region);
  requireBoundaryTriangles(*this, linkedMesh(), region, allowInteriorFaces);
}

std::unique_ptr<EnergyTerm> ChassaignacLayerForceField::makeTerm(const TetMesh& rest) const {
  checkRest(rest);
  requirePositiveAreas(*this, rest, triangles_, region);
  return std::make_unique<ChassaignacTerm>(rest, triangles_, coefficient(), epsilon());
}

}  // namespace sutura
