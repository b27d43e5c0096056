#pragma once
// <SkinBending>: the bending energy of the skin on a surface region (SkinBending.h for the
// formula), with the bending stiffness D = E h³ / (12 (1 − ν²)) of the skin's youngModulus,
// thickness and poissonRatio. Not in the paper's model; with it, a compressed skin no longer
// wrinkles at the scale of the mesh (docs/model.md, "Skin bending").
//
//   <SkinMembrane mesh="@/breast" region="skin"/>
//   <SkinBending mesh="@/breast" region="skin"/>      defaults as SkinMembrane: D = 2.3e-5 N m
//
// The region's triangles must be boundary faces of the volume mesh, consistently oriented
// (each edge shared by at most two, traversed once each way); the rest angles are those of
// the stage's rest shape, so a curved rest surface is stress-free.
#include <array>
#include <vector>

#include "components/forcefields/ForceFieldComponent.h"
#include "components/forcefields/SkinBending.h"

namespace sutura {

class SkinBendingForceField : public ForceFieldComponent {
 public:
  RequiredData<std::string> region{this, "region", "Surface region of the mesh that carries the skin",
                                   NonEmpty()};
  Data<bool> allowInteriorFaces{
      this, "allowInteriorFaces", false,
      "Accept triangles of the region inside the body (by default every one must be "
      "a boundary face of the volume mesh)"};
  Data<double> youngModulus{this,
                            "youngModulus",
                            56e3,
                            "Young's modulus E of the skin (default: in vivo aspiration, docs/materials.md, "
                            "as SkinMembrane)",
                            "Pa",
                            Positive()};
  Data<double> thickness{this, "thickness", 1.55e-3, "Skin thickness h (default as SkinMembrane)",
                         "m",  Positive()};
  Data<double> poissonRatio{this, "poissonRatio",
                            0.5,  "Poisson's ratio ν of the skin, in (-1, 0.5] (default as SkinMembrane)",
                            "",   HalfOpenInterval(-1.0, 0.5)};

  void init() override;
  std::unique_ptr<EnergyTerm> makeTerm(const TetMesh& rest) const override;
  double bendingStiffness() const {
    return plateBendingStiffness(youngModulus(), thickness(), poissonRatio());
  }

 private:
  std::vector<std::array<int, 3>> triangles_;  // the region's, resolved by init()
  std::vector<HingeTopology> hinges_;          // from them (init()); stiffness and angle per rest shape
};

}  // namespace sutura
