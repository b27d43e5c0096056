#pragma once
// The Chassaignac (retro-mammary) sliding layer: the paper's J4 (§4, §5.2) on a Surface
// region Γ_C, a resistance to the displacement of the breast's back from its rest place:
//   J4 = Σ_{T ⊂ Γ_C} |T|/3 c Σ_i φ(f_i − P_i),   φ(u) = sqrt(|u|² + ε²) − ε,
// with P_i the REST positions of the triangle's nodes (for the gravity stage: the sutured
// shape). φ is the smooth form of the paper's |u|, which is not differentiable at u = 0:
// φ(0) = 0, φ(u) → |u| − ε for |u| >> ε, and for |u| << ε it is the spring |u|²/(2ε).
//
// Units: c in Pa (J4 = c × length × area); ε in m. No published value of c exists
// (docs/materials.md): c is the tangential traction (Pa) the layer opposes to a sliding of the
// back by more than ε. For scale, the weight of a 5 cm column of tissue is
// ρ g h ≈ 1000 × 9.81 × 0.05 ≈ 500 Pa. ε defaults to 1e-4 m (0.1 mm), well below the
// centimetre displacements of the gravity stage, so J4 ≈ the paper's c|u| there.
#include <array>
#include <string>
#include <vector>

#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

class ChassaignacTerm : public EnergyTerm {
 public:
  static constexpr double kDefaultEpsilon = 1e-4;  // m

  // `triangles`: the layer's triangles of `rest` (node triples, e.g. a Surface region's);
  // `coefficient` c >= 0 in Pa; `epsilon` ε > 0 in m. Preconditions (asserted; the
  // ChassaignacLayer component checks them): those values finite, valid node indices, no
  // triangle of zero rest area.
  ChassaignacTerm(const TetMesh& rest, std::vector<std::array<int, 3>> triangles, double coefficient,
                  double epsilon = kDefaultEpsilon);

  std::string label() const override { return "ChassaignacLayer"; }
  int nodesPerElement() const override { return 3; }
  int elementCount() const override { return static_cast<int>(nodes_.size()); }
  const int* elementNodes(int e) const override { return nodes_[e].data(); }
  // Always feasible for finite positions; false for non-finite input.
  bool evaluateElement(int e, const double* xe, double& value, double* grad, double* hess) const override;

  double coefficient() const { return coefficient_; }
  double epsilon() const { return epsilon_; }
  double restArea(int e) const { return area_[e]; }  // m²

 private:
  double coefficient_, epsilon_;
  std::vector<std::array<int, 3>> nodes_;
  std::vector<std::array<double, 9>> restPositions_;  // P_i of the element's nodes, node-major
  std::vector<double> area_;
};

}  // namespace sutura
