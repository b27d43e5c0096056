#pragma once
// <Gravity>: the paper's J3, a uniform body force ρ a_g on the tetrahedra of a volume
// region, lumped on their nodes (Gravity.h).
//
//   <Gravity mesh="@/breast" density="1000" acceleration="0 0 -9.81"/>
//
// Defaults: ρ = 1000 kg/m³, the upper end of 940–1000 kg/m³ measured on mammaplasty
// specimens (docs/materials.md); a_g = (0, 0, −9.81) m/s², a standing patient (z up).
#include "components/forcefields/ForceFieldComponent.h"
#include "components/forcefields/Gravity.h"

namespace sutura {

class GravityForceField : public ForceFieldComponent {
 public:
  Data<std::string> region{this, "region", "", "Volume region of the mesh (empty: every tetrahedron)"};
  Data<double> density{this,     "density",
                       1000.0,   "Mass density ρ per unit rest volume (default: docs/materials.md)",
                       "kg/m^3", Positive()};
  Data<Vec3> acceleration{this, "acceleration", Vec3(0.0, 0.0, -9.81),
                          "Gravitational acceleration a_g (standing patient: 0 0 -9.81; supine: 0 -9.81 0)",
                          "m/s^2"};

  void init() override;
  std::unique_ptr<EnergyTerm> makeTerm(const TetMesh& rest) const override;

 private:
  std::vector<int> tets_;  // the region's tetrahedra, resolved by init()
};

}  // namespace sutura
