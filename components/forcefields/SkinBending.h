#pragma once
// Bending of the skin (not in the paper's model): the discrete-shell hinge energy of a
// triangulated surface (Grinspun, Hirani, Desbrun & Schröder 2003, "Discrete shells", SCA),
// summed over the edges shared by two triangles of the region:
//   E = Σ_e k_e (θ_e − θ̄_e)²,   k_e = 3 D |ē|² / (2 (Ā₁ + Ā₂)),
// θ_e the signed angle between the normals of the edge's two triangles, θ̄_e, |ē|, Ā₁, Ā₂
// its rest angle, edge length and triangle areas, and D = E h³ / (12 (1 − ν²)) the bending
// stiffness of a plate of thickness h (N m). The constant makes E equal the mean-curvature
// energy ∫ D/2 (2H)² dA for a sphere on an equilateral mesh (docs/model.md, "Skin bending");
// for a cylinder the hinge sum is about 1.5 times that energy, the known anisotropy of the
// hinge discretisation.
// Derivatives are exact: the element energy is evaluated on HessianJet<12> (HessianJet.h).
#include <array>
#include <string>
#include <vector>

#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

// Bending stiffness D (N m) of a plate: E (Pa), h (m), ν in (−1, 0.5].
double plateBendingStiffness(double youngModulus, double thickness, double poissonRatio);

// One hinge: the shared edge (nodes[0], nodes[1]) and the opposite nodes of its two
// triangles, nodes[2] in the one that traverses the edge from nodes[0] to nodes[1].
struct SkinHinge {
  std::array<int, 4> nodes{};
  double stiffness = 0;  // k_e, J
  double restAngle = 0;  // θ̄_e, rad
};

// The hinges of a triangulated surface: one per edge shared by two triangles (an edge of
// one triangle is on the surface's border and has none), with the triangles' indices.
// Throws std::invalid_argument naming the triangles and the edge when two triangles
// traverse an edge the same way: the surface is not consistently oriented, or more than
// two triangles share the edge.
struct HingeTopology {
  std::array<int, 4> nodes{};      // as SkinHinge::nodes
  std::array<int, 2> triangles{};  // the one traversing nodes[0] -> nodes[1] first
};
std::vector<HingeTopology> surfaceHinges(const std::vector<std::array<int, 3>>& triangles);

// Each hinge's stiffness k_e and rest angle θ̄_e at the rest positions `rest` (3 x nodes, m)
// for a bending stiffness D (N m). Precondition: no triangle of zero rest area.
std::vector<SkinHinge> restHinges(const std::vector<HingeTopology>& hinges,
                                  const std::vector<std::array<int, 3>>& triangles,
                                  const Eigen::Matrix3Xd& rest, double bendingStiffness);

// The signed dihedral angle of a hinge at positions x0..x3, rad: 0 when its two triangles
// are coplanar (on opposite sides of the edge, consistently oriented), its sign set by their
// orientation, the same at rest and deformed.
double hingeAngle(const Vec3& x0, const Vec3& x1, const Vec3& x2, const Vec3& x3);

class SkinBendingTerm : public EnergyTerm {
 public:
  // Preconditions (asserted; the SkinBending component checks them): stiffness >= 0, finite.
  explicit SkinBendingTerm(std::vector<SkinHinge> hinges);

  std::string label() const override { return "SkinBending"; }
  int nodesPerElement() const override { return 4; }
  int elementCount() const override { return static_cast<int>(hinges_.size()); }
  const int* elementNodes(int e) const override { return hinges_[e].nodes.data(); }
  // Infeasible (false) when a triangle of the hinge has collapsed (no normal).
  bool evaluateElement(int e, const double* xe, double& value, double* grad, double* hess) const override;

  const std::vector<SkinHinge>& hinges() const { return hinges_; }

 private:
  std::vector<SkinHinge> hinges_;
};

}  // namespace sutura
