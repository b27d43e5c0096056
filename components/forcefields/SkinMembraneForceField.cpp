#include "components/forcefields/SkinMembraneForceField.h"

#include "components/forcefields/ForceFieldRegions.h"
#include "components/forcefields/RelaxedSkinMembrane.h"
#include "framework/mechanics/mesh/RegionChecks.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    SkinMembraneForceField, "SkinMembrane", "forcefield",
    "Skin membrane on a surface region: the paper's W_sk per unit rest area (mu, lambda in N/m or E, h, nu)");

void SkinMembraneForceField::init() {
  const bool lame = mu.isSet() || lambda.isSet();
  const bool young = youngModulus.isSet() || thickness.isSet() || poissonRatio.isSet();
  if (lame && young)
    fail(
        youngModulus.isSet() ? youngModulus.name()
        : thickness.isSet()  ? thickness.name()
                             : poissonRatio.name(),
        "give the skin either as mu and lambda (N/m) or as youngModulus, thickness and poissonRatio, not both");
  if (lame && !(mu.isSet() && lambda.isSet()))
    fail(mu.isSet() ? lambda : mu, "mu and lambda must be given together");
  // The field limits (mu > 0, lambda >= 0, E > 0, h > 0, -1 < nu <= 0.5) are checked before init().
  parameters_ = lame ? LameParameters{mu(), lambda()}
                     : membraneLameFromYoungPoisson(youngModulus(), poissonRatio(), thickness());
  triangles_ = selectTriangles(*this, linkedMesh(), region);
  requireBoundaryTriangles(*this, linkedMesh(), region, allowInteriorFaces);
}

std::unique_ptr<EnergyTerm> SkinMembraneForceField::makeTerm(const TetMesh& rest) const {
  checkRest(rest);
  requirePositiveAreas(*this, rest, triangles_, region);
  if (wrinkling() == MembraneWrinkling::Relaxed)
    return std::make_unique<RelaxedSkinMembraneTerm>(rest, triangles_, parameters_.mu, parameters_.lambda);
  return std::make_unique<SkinMembraneTerm>(rest, triangles_, parameters_.mu, parameters_.lambda);
}

}  // namespace sutura
