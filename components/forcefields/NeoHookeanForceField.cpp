#include "components/forcefields/NeoHookeanForceField.h"

#include "components/forcefields/ForceFieldRegions.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    NeoHookeanForceField, "NeoHookean", "forcefield",
    "Compressible neo-Hookean tetrahedra: the paper's breast energy W_br (mu, lambda or E, nu)");

void NeoHookeanForceField::init() {
  const bool lame = mu.isSet() || lambda.isSet();
  const bool young = youngModulus.isSet() || poissonRatio.isSet();
  if (lame && young)
    fail(mu.isSet() ? youngModulus.name() : poissonRatio.name(),
         "give the material either as mu and lambda or as youngModulus and poissonRatio, not both");
  if (lame && !(mu.isSet() && lambda.isSet()))
    fail(mu.isSet() ? lambda : mu, "mu and lambda must be given together");
  // The field limits (mu > 0, lambda >= 0, E > 0, -1 < nu < 0.5) are checked before init().
  parameters_ = lame ? LameParameters{mu(), lambda()} : lameFromYoungPoisson(youngModulus(), poissonRatio());
  tets_ = selectTetrahedra(*this, linkedMesh(), region);
  if (tets_.empty()) fail(mesh, "the mesh has no tetrahedra");
}

std::unique_ptr<EnergyTerm> NeoHookeanForceField::makeTerm(const TetMesh& rest) const {
  checkRest(rest);
  requirePositiveVolumes(*this, rest, tets_);
  return std::make_unique<NeoHookeanTerm>(rest, parameters_.mu, parameters_.lambda, tets_);
}

}  // namespace sutura
