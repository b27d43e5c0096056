#pragma once
// Compressible neo-Hookean tetrahedra: the paper's breast energy (§2.2, §3.3.1)
//   W_br(F) = μ/2 (tr FᵀF − 3 − 2 ln J) + λ/2 (J − 1)²,   J = det F,
// per unit rest volume, with F constant on each linear tetrahedron (F = Ds Dm⁻¹).
// Energy unit: J (W_br in Pa times the rest volume in m³).
#include <array>
#include <string>
#include <vector>

#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

struct LameParameters {
  double mu = 0;      // shear modulus μ, Pa (N/m for membranes)
  double lambda = 0;  // first Lamé parameter λ, Pa (N/m for membranes)
};

// Isotropic 3D conversion from Young's modulus E (Pa) and Poisson's ratio ν:
//   μ = E / (2 (1 + ν)),   λ = E ν / ((1 + ν)(1 − 2ν)).
// Precondition (asserted): E > 0 and −1 < ν < 0.5 (ν = 0.5 would make λ infinite); the
// NeoHookean component's field limits guarantee it.
// Example (docs/materials.md): E = 3 kPa, ν = 0.45 gives μ = 1034.5 Pa, λ = 9310.3 Pa.
LameParameters lameFromYoungPoisson(double youngModulus, double poissonRatio);

class NeoHookeanTerm : public EnergyTerm {
 public:
  // `rest`: the rest configuration (its points) and connectivity; `tets`: the mesh
  // tetrahedra the energy acts on (the first form: every one). Preconditions (asserted;
  // the NeoHookean component checks them, ForceFieldRegions.h): `mu` > 0 and `lambda` >= 0
  // in Pa, finite; valid tetrahedron indices; a positive rest volume for each.
  NeoHookeanTerm(const TetMesh& rest, double mu, double lambda);
  NeoHookeanTerm(const TetMesh& rest, double mu, double lambda, std::vector<int> tets);

  std::string label() const override { return "NeoHookean"; }
  int nodesPerElement() const override { return 4; }
  int elementCount() const override { return static_cast<int>(nodes_.size()); }
  const int* elementNodes(int e) const override { return nodes_[e].data(); }
  bool evaluateElement(int e, const double* xe, double& value, double* grad, double* hess) const override;
  // The same kernel, one element per SIMD lane, each lane with evaluateElement's bits.
  bool hasLaneKernel() const override { return true; }
  bool evaluateLanes(int first, int count, const double* xe, double* value, double* grad,
                     double* hess) const override;
  double elementJacobian(int e, const double* xe) const override;
  // Through the stress derivative's closed-form eigensystem (NeoHookean.cpp): no 12 x 12
  // eigensolver.
  bool projectElementHessian(int e, const double* xe, double* hess) const override;

  double mu() const { return mu_; }
  double lambda() const { return lambda_; }
  // Rest volume of element e, m³, and the mesh tetrahedron it comes from.
  double restVolume(int e) const { return rest_[e].volume; }
  int meshTetrahedron(int e) const { return meshTet_[e]; }

  // The density W_br(F) itself (Pa), +inf when det F <= 0: for closed-form checks.
  static double density(double mu, double lambda, const double* F3x3ColumnMajor);

 private:
  double mu_, lambda_;
  std::vector<std::array<int, 4>> nodes_;
  std::vector<int> meshTet_;
  // What the kernel needs of the rest shape: Dm⁻¹ (column-major; its rows are the
  // shape-function gradients d_1..d_3 of nodes 1..3, d_0 = −Σ d_a), the rest volume V and
  // 1/(6V), so that J = e1·(e2 × e3)/(6V) on the deformed edges e_i = x_i − x_0
  // (NeoHookean.cpp).
  struct RestElement {
    double dmInv[9];
    double volume, inverseSixVolume;
  };
  std::vector<RestElement> rest_;
};

}  // namespace sutura
