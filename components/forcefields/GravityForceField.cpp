#include "components/forcefields/GravityForceField.h"

#include "components/forcefields/ForceFieldRegions.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    GravityForceField, "Gravity", "forcefield",
    "Gravity on a volume region: the paper's J3 (density in kg/m^3, acceleration in m/s^2), reported as "
    "-rho a.u, the displacement u from the stage's rest shape (origin independent; same minimiser as -rho a.x)");

void GravityForceField::init() {
  tets_ = selectTetrahedra(*this, linkedMesh(), region);
  if (tets_.empty()) fail(mesh, "the mesh has no tetrahedra");
}

std::unique_ptr<EnergyTerm> GravityForceField::makeTerm(const TetMesh& rest) const {
  checkRest(rest);
  requirePositiveVolumes(*this, rest, tets_);
  return std::make_unique<GravityTerm>(rest, density(), acceleration(), tets_);
}

}  // namespace sutura
