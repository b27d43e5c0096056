#pragma once
// <ChassaignacLayer>: the paper's J4, the retro-mammary sliding layer on a surface region,
// with the smooth norm sqrt(|u|² + ε²) − ε (Chassaignac.h for the formula and the scale
// of c).
//
//   <ChassaignacLayer mesh="@/breast" region="back" coefficient="500" epsilon="1e-4"/>
//
// No published value of c exists (docs/materials.md), so `coefficient` has no default.
#include "components/forcefields/Chassaignac.h"
#include "components/forcefields/ForceFieldComponent.h"

namespace sutura {

class ChassaignacLayerForceField : public ForceFieldComponent {
 public:
  RequiredData<std::string> region{this, "region",
                                   "Surface region that slides on the chest (the paper's Γ_C)", NonEmpty()};
  Data<bool> allowInteriorFaces{
      this, "allowInteriorFaces", false,
      "Accept triangles of the region inside the body (by default every one must be a "
      "boundary face of the volume mesh)"};
  RequiredData<double> coefficient{
      this, "coefficient",
      "Chassaignac coefficient c: tangential traction opposing a sliding larger than epsilon "
      "(no published value; the weight of a 5 cm tissue column is about 500 Pa)",
      "Pa", NonNegative()};
  Data<double> epsilon{
      this,
      "epsilon",
      ChassaignacTerm::kDefaultEpsilon,
      "Smoothing length ε of the norm sqrt(|u|^2 + ε^2) - ε (default 0.1 mm, far below the stage's "
      "displacements)",
      "m",
      Positive()};

  void init() override;
  std::unique_ptr<EnergyTerm> makeTerm(const TetMesh& rest) const override;

 private:
  std::vector<std::array<int, 3>> triangles_;  // the region's triangles, resolved by init()
};

}  // namespace sutura
