#pragma once
// <SkinMembrane>: the paper's skin energy W_sk per unit rest area on a surface region
// (SkinMembrane.h for the formula). Membrane moduli mu and lambda in N/m, or the skin's
// 3D youngModulus (Pa) and thickness (m), with poissonRatio, converted under plane
// stress (membraneLameFromYoungPoisson); never both.
//
//   <SkinMembrane mesh="@/breast" region="skin" mu="29" lambda="58"/>
//   <SkinMembrane mesh="@/breast" region="skin" youngModulus="56e3" thickness="1.55e-3"/>
//
// Defaults: E = 56 kPa (breast skin, in vivo aspiration), h = 1.55 mm (in vivo suction
// study), ν = 0.5 (incompressible skin, an assumption); docs/materials.md. They give
// μs = 28.9 N/m, λs = 57.9 N/m.
#include "components/forcefields/ForceFieldComponent.h"
#include "components/forcefields/SkinMembrane.h"
#include "framework/base/EnumWords.h"

namespace sutura {

// How the skin answers compression: as the paper's membrane (it carries compressive stress
// and, having no bending stiffness, wrinkles at the scale of the mesh), or with the relaxed
// tension-field energy (RelaxedSkinMembrane.h: no stress in a compressed direction).
enum class MembraneWrinkling { None, Relaxed };
SUTURA_ENUM_WORDS(MembraneWrinkling, {MembraneWrinkling::None, "none"},
                  {MembraneWrinkling::Relaxed, "relaxed"})
inline const char* toString(MembraneWrinkling w) { return enumWord(w); }

class SkinMembraneForceField : public ForceFieldComponent {
 public:
  static constexpr double kDefaultYoungModulus = 56e3;  // Pa
  static constexpr double kDefaultThickness = 1.55e-3;  // m
  static constexpr double kDefaultPoissonRatio = 0.5;

  RequiredData<std::string> region{this, "region", "Surface region of the mesh that carries the skin",
                                   NonEmpty()};
  Data<bool> allowInteriorFaces{
      this, "allowInteriorFaces", false,
      "Accept triangles of the region inside the body (by default every one must be a "
      "boundary face of the volume mesh: a membrane inside the tissue is a meshing error)"};
  Data<double> mu{
      this,
      "mu",
      membraneLameFromYoungPoisson(kDefaultYoungModulus, kDefaultPoissonRatio, kDefaultThickness).mu,
      "Membrane shear modulus μs (set together with lambda, instead of youngModulus/thickness)",
      "N/m",
      Positive()};
  Data<double> lambda{
      this,
      "lambda",
      membraneLameFromYoungPoisson(kDefaultYoungModulus, kDefaultPoissonRatio, kDefaultThickness).lambda,
      "Membrane first Lamé parameter λs (set together with mu)",
      "N/m",
      NonNegative()};
  Data<double> youngModulus{
      this,
      "youngModulus",
      kDefaultYoungModulus,
      "Young's modulus E of the skin (instead of mu/lambda; default: in vivo aspiration, docs/materials.md)",
      "Pa",
      Positive()};
  Data<double> thickness{this, "thickness", kDefaultThickness, "Skin thickness h (with youngModulus)",
                         "m",  Positive()};
  Data<double> poissonRatio{this,
                            "poissonRatio",
                            kDefaultPoissonRatio,
                            "Poisson's ratio ν of the skin, in (-1, 0.5]",
                            "",
                            HalfOpenInterval(-1.0, 0.5)};
  Data<MembraneWrinkling> wrinkling{
      this, "wrinkling", MembraneWrinkling::None,
      "none (the paper's membrane energy, which carries compression: a compressed skin then "
      "wrinkles at the scale of the mesh and its shape has no mesh limit there), relaxed (the "
      "tension-field energy of Pipkin 1986: a compressed direction carries no stress, as a "
      "sheet of vanishing bending stiffness that wrinkles; identical to none wherever the skin "
      "is in tension both ways)"};

  void init() override;
  std::unique_ptr<EnergyTerm> makeTerm(const TetMesh& rest) const override;
  const LameParameters& parameters() const { return parameters_; }

 private:
  LameParameters parameters_;
  std::vector<std::array<int, 3>> triangles_;  // the region's triangles, resolved by init()
};

}  // namespace sutura
