#pragma once
// Gravity: the paper's J3 (§5.2), the work of a uniform body force with the tetrahedron's
// mass lumped equally on its four nodes, measured from the stage's rest shape X:
//   J3 = −Σ_tets |τ|/4 ρ a_g · (u1 + u2 + u3 + u4),   u = f − X
// (exact for linear elements: it equals −∫ ρ a_g · u dV). The paper's −ρ a_g · f differs
// from it by a constant (ρ a_g · Σ X), so the minimiser is the same, but the reported energy
// does not depend on where the origin is and compares with other codes' −ρ a·u. Linear in
// the positions, so its Hessian is zero. Energy unit J.
#include <array>
#include <string>
#include <vector>

#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

class GravityTerm : public EnergyTerm {
 public:
  // `density` ρ > 0 in kg/m³ (rest configuration: mass per unit rest volume);
  // `acceleration` a_g in m/s², finite (standing patient: (0, 0, −9.81)); `tets`: the mesh
  // tetrahedra it acts on (the first form: every one). Preconditions (asserted; the Gravity
  // component checks them): as NeoHookeanTerm's.
  GravityTerm(const TetMesh& rest, double density, const Vec3& acceleration = Vec3(0.0, 0.0, -9.81));
  GravityTerm(const TetMesh& rest, double density, const Vec3& acceleration, const std::vector<int>& tets);

  std::string label() const override { return "Gravity"; }
  int nodesPerElement() const override { return 4; }
  int elementCount() const override { return static_cast<int>(nodes_.size()); }
  const int* elementNodes(int e) const override { return nodes_[e].data(); }
  // Always feasible (true) for finite positions; false for non-finite input.
  bool evaluateElement(int e, const double* xe, double& value, double* grad, double* hess) const override;
  bool hasConstantHessian() const override { return true; }

  double density() const { return density_; }
  const Vec3& acceleration() const { return acceleration_; }
  // Total mass ρ Σ|τ| of the selected tetrahedra, kg.
  double totalMass() const;

 private:
  double density_;
  Vec3 acceleration_;
  std::vector<std::array<int, 4>> nodes_;
  double totalVolume_ = 0;       // m³
  std::vector<Vec3> nodeForce_;  // |τ|/4 ρ a_g per element: the force on each of its nodes, N
  std::vector<Vec3> restSum_;    // sum of the element's four rest positions, m
};

}  // namespace sutura
