#pragma once
// The skin membrane with its relaxed (tension-field) energy: a membrane that cannot carry
// compression, as a sheet of vanishing bending stiffness wrinkles instead (Pipkin 1986,
// "The relaxed energy density for isotropic elastic membranes", IMA J. Appl. Math. 36:85-99).
// With the principal stretches λ1 <= λ2 of a triangle (C = F∥ᵀF∥ has eigenvalues λ1², λ2²)
// and W(λ1, λ2) the membrane energy of SkinMembrane.h,
//   taut      (λ1 >= ν(λ2)):       W_rel = W(λ1, λ2),
//   wrinkled  (λ1 <  ν(λ2), λ2 > 1): W_rel = W(ν(λ2), λ2),
//   slack     (λ2 <= 1):            W_rel = 0,
// where ν(λ2) is the natural width, the λ1 of uniaxial tension λ2 (∂W/∂λ1 = 0):
//   (μs + λs λ2²) ν² − λs λ2 ν − μs = 0.
// W_rel is C¹ (the stress is continuous across the three regimes) and is convex in the
// compressed direction (zero stiffness there), so a compressed skin no longer has
// wrinkles at the scale of the mesh. Taut triangles are evaluated by SkinMembraneTerm.
// Triangles whose principal stretches are equal to within 1e-6 (the rest shape, where the
// three regimes meet) are taut, or slack if their area has shrunk: there the stretches
// computed from tr C and det C are rounding, and a wrinkled Hessian would be noise.
#include <array>
#include <string>
#include <vector>

#include "components/forcefields/SkinMembrane.h"
#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

enum class MembraneRegime { Taut, Wrinkled, Slack };

class RelaxedSkinMembraneTerm : public EnergyTerm {
 public:
  // Same arguments and preconditions as SkinMembraneTerm.
  RelaxedSkinMembraneTerm(const TetMesh& rest, std::vector<std::array<int, 3>> triangles, double mu,
                          double lambda);

  std::string label() const override { return "SkinMembrane"; }
  int nodesPerElement() const override { return 3; }
  int elementCount() const override { return exact_.elementCount(); }
  const int* elementNodes(int e) const override { return exact_.elementNodes(e); }
  bool evaluateElement(int e, const double* xe, double& value, double* grad, double* hess) const override;
  double elementJacobian(int e, const double* xe) const override { return exact_.elementJacobian(e, xe); }

  // The regime of a triangle with principal stretches lambda1 <= lambda2.
  MembraneRegime regime(double lambda1, double lambda2) const;
  // ν(λ2): the natural width under uniaxial tension λ2 (> 0).
  double naturalWidth(double lambda2) const;

 private:
  SkinMembraneTerm exact_;
  double mu_, lambda_;
  std::vector<std::array<double, 4>> dmInv_;  // Dm⁻¹ (2×2, column-major), as in SkinMembraneTerm
};

}  // namespace sutura
