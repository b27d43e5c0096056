#pragma once
// <NeoHookean>: the paper's breast energy W_br on the tetrahedra of a volume region
// (NeoHookean.h for the formula). Material: mu and lambda, or youngModulus and
// poissonRatio (converted by lameFromYoungPoisson), never both.
//
//   <NeoHookean mesh="@/breast" mu="1034" lambda="9310"/>
//   <NeoHookean mesh="@/breast" youngModulus="3000" poissonRatio="0.45"/>
//
// Defaults: E = 3.0 kPa, the in vivo breast (fat + gland) modulus measured by aspiration
// on 7 volunteers (Payan group; docs/materials.md), and ν = 0.45 (nearly incompressible soft
// tissue; an assumption, not a measurement): μ = 1034.5 Pa, λ = 9310.3 Pa.
#include "components/forcefields/ForceFieldComponent.h"
#include "components/forcefields/NeoHookean.h"

namespace sutura {

class NeoHookeanForceField : public ForceFieldComponent {
 public:
  static constexpr double kDefaultYoungModulus = 3000.0;  // Pa
  static constexpr double kDefaultPoissonRatio = 0.45;

  Data<std::string> region{this, "region", "", "Volume region of the mesh (empty: every tetrahedron)"};
  Data<double> mu{this,
                  "mu",
                  lameFromYoungPoisson(kDefaultYoungModulus, kDefaultPoissonRatio).mu,
                  "Shear modulus μ (set together with lambda, instead of youngModulus/poissonRatio)",
                  "Pa",
                  Positive()};
  Data<double> lambda{this,
                      "lambda",
                      lameFromYoungPoisson(kDefaultYoungModulus, kDefaultPoissonRatio).lambda,
                      "First Lamé parameter λ (set together with mu)",
                      "Pa",
                      NonNegative()};
  Data<double> youngModulus{
      this,
      "youngModulus",
      kDefaultYoungModulus,
      "Young's modulus E (instead of mu/lambda; default: in vivo breast tissue, docs/materials.md)",
      "Pa",
      Positive()};
  Data<double> poissonRatio{this,
                            "poissonRatio",
                            kDefaultPoissonRatio,
                            "Poisson's ratio ν, in (-1, 0.5) (instead of mu/lambda)",
                            "",
                            OpenInterval(-1.0, 0.5)};

  void init() override;
  std::unique_ptr<EnergyTerm> makeTerm(const TetMesh& rest) const override;
  // The Lamé parameters in use (valid after init()).
  const LameParameters& parameters() const { return parameters_; }

 private:
  LameParameters parameters_;
  std::vector<int> tets_;  // the region's tetrahedra, resolved by init()
};

}  // namespace sutura
