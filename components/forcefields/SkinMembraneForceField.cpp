#include "components/forcefields/SkinMembraneForceField.h"

#include "components/forcefields/ForceFieldRegions.h"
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
  parameters_ = lame ? LameParameters{mu(), lambda()} : guarded([&] {
    return membraneLameFromYoungPoisson(youngModulus(), poissonRatio(), thickness());
  });
  const TetMesh& m = linkedMesh();
  guarded([&] { return selectTriangles(m, region(), "SkinMembrane"); });
  if (!allowInteriorFaces())
    guarded([&] {
      mesh::requireBoundarySurface(m, region(), "SkinMembrane", "region", allowInteriorFaces.name());
    });
}

std::unique_ptr<EnergyTerm> SkinMembraneForceField::makeTerm(const TetMesh& rest) const {
  checkRest(rest);
  return guarded(
      [&] { return std::make_unique<SkinMembraneTerm>(rest, region(), parameters_.mu, parameters_.lambda); });
}

}  // namespace sutura
