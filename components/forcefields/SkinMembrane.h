#pragma once
// Skin membrane on a Surface region: the paper's W_sk (§2.2, §3.3.2) per unit REST area,
// written rotation-invariantly (docs/notation.md §3). For a linear triangle with rest edges Dm
// (2×2, in an orthonormal frame of the rest triangle) and deformed edges Ds (3×2):
//   F∥ = Ds Dm⁻¹ (3×2),  C = F∥ᵀF∥ = Dm⁻ᵀ DsᵀDs Dm⁻¹ (2×2),  J = sqrt(det C) (area ratio),
//   W_sk = μs/2 (tr C − 2 − ln det C) + λs/2 (J − 1)².
// tr C = tr(F∥ᵀF∥) and ln det C = 2 ln det F∥, so this is the paper's W_sk with its
// continuous "−2" (the discrete formula's "−3" is a typo; a constant does not move the
// minimiser but would make a stress-free sheet carry energy).
// μs and λs are MEMBRANE moduli in N/m (force per unit length); energy unit J.
#include <array>
#include <string>
#include <vector>

#include "components/forcefields/NeoHookean.h"
#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

// Membrane (N/m) moduli of a thin isotropic sheet of thickness h (m) from its 3D Young's
// modulus E (Pa) and Poisson's ratio ν, under plane stress (the sheet's normal stress is
// zero), so that the small-strain limit of W_sk is the plane-stress energy of the sheet:
//   μs = E h / (2 (1 + ν)),   λs = E h ν / (1 − ν²).
// ν = 0.5 (incompressible skin) is allowed: λs = 2 μs. Precondition (asserted; the
// SkinMembrane component's field limits guarantee it): E > 0, h > 0, −1 < ν <= 0.5.
// Example: E = 56 kPa (aspiration), h = 1.55 mm, ν = 0.5 -> μs = 28.9 N/m, λs = 57.9 N/m.
LameParameters membraneLameFromYoungPoisson(double youngModulus, double poissonRatio, double thickness);

class SkinMembraneTerm : public EnergyTerm {
 public:
  // `rest`: rest configuration; `triangles`: the skin triangles (node triples, e.g. a
  // Surface region's). Preconditions (asserted; the SkinMembrane component checks them,
  // ForceFieldRegions.h): `mu` > 0 and `lambda` >= 0 in N/m, finite; valid node indices;
  // no triangle of zero rest area.
  SkinMembraneTerm(const TetMesh& rest, std::vector<std::array<int, 3>> triangles, double mu, double lambda);

  std::string label() const override { return "SkinMembrane"; }
  int nodesPerElement() const override { return 3; }
  int elementCount() const override { return static_cast<int>(nodes_.size()); }
  const int* elementNodes(int e) const override { return nodes_[e].data(); }
  // Infeasible (false) when det C <= 0 (a collapsed triangle) or non-finite.
  bool evaluateElement(int e, const double* xe, double& value, double* grad, double* hess) const override;
  // The area ratio J = sqrt(det C) (>= 0: a surface has no intrinsic orientation).
  double elementJacobian(int e, const double* xe) const override;

  double mu() const { return mu_; }
  double lambda() const { return lambda_; }
  double restArea(int e) const { return rest_[e].area; }  // m²

  // W_sk (N/m) for a 2×2 right Cauchy-Green tensor C (column-major); +inf when det C <= 0.
  static double density(double mu, double lambda, const double* C2x2ColumnMajor);

 private:
  double mu_, lambda_;
  std::vector<std::array<int, 3>> nodes_;
  // What the kernel needs of the rest triangle: Dm⁻¹ (2×2, column-major; its rows are the
  // shape-function gradients d_1, d_2 of nodes 1, 2 in the rest frame), the rest area A and
  // 1/(2A), so that J = |e1 × e2|/(2A) on the deformed edges (SkinMembrane.cpp).
  struct RestTriangle {
    double dmInv[4];
    double area, inverseTwiceArea;
  };
  std::vector<RestTriangle> rest_;
};

}  // namespace sutura
