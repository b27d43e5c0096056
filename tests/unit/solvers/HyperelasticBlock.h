#pragma once
// Hyperelastic boxes as MinimizationProblems, built directly from the mechanics classes
// (NeoHookeanTerm, GravityTerm, ConstraintSet, ReducedSystem): the solver tests' and the
// solver benchmark's realistic problems.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "components/forcefields/Gravity.h"
#include "components/forcefields/NeoHookean.h"
#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/ReducedSystem.h"
#include "framework/mechanics/mesh/BoxMesh.h"

namespace sutura::test {

struct HyperelasticBlock {
  TetMesh mesh;
  std::unique_ptr<NeoHookeanTerm> elastic;
  std::unique_ptr<GravityTerm> gravity;  // null when unloaded
  AffineMap map;
  std::unique_ptr<ReducedSystem> system;
  Vector start;  // reduced unknowns of the rest shape (projected onto the constraints)

  int tetCount() const { return mesh.tetCount(); }
  Vector positions(const Vector& X) const { return map.apply(X); }

  // Breast-like soft tissue by default: E = 3 kPa, nu = 0.45 (docs/materials.md: mu = 1034.5 Pa,
  // lambda = 9310.3 Pa), density 1000 kg/m^3. The face `fixedFace` is clamped at rest.
  static std::unique_ptr<HyperelasticBlock> gravityLoaded(const Vec3& size, const std::array<int, 3>& cells,
                                                          const Vec3& acceleration = Vec3(0, -9.81, 0),
                                                          double mu = 1034.5, double lambda = 9310.3,
                                                          double density = 1000.0,
                                                          const std::string& fixedFace = "zmin") {
    auto b = std::make_unique<HyperelasticBlock>();
    b->mesh = mesh::makeBoxMesh(Vec3::Zero(), size, cells);
    b->elastic = std::make_unique<NeoHookeanTerm>(b->mesh, mu, lambda);
    b->gravity = std::make_unique<GravityTerm>(b->mesh, density, acceleration);
    ConstraintSet constraints(b->mesh);
    constraints.fixAt(b->mesh.region(fixedFace).nodes, b->mesh.positions(), "base");
    b->finish(constraints, {b->elastic.get(), b->gravity.get()});
    return b;
  }

  // Every boundary node at F X (an affine deformation); interior nodes free, starting at
  // rest. Linear tetrahedra reproduce affine fields and a uniform F is in equilibrium, so
  // the minimiser puts every interior node at F X as well.
  static std::unique_ptr<HyperelasticBlock> prescribedStretch(const Vec3& size,
                                                              const std::array<int, 3>& cells, const Mat3& F,
                                                              double mu = 1034.5, double lambda = 9310.3) {
    auto b = std::make_unique<HyperelasticBlock>();
    b->mesh = mesh::makeBoxMesh(Vec3::Zero(), size, cells);
    b->elastic = std::make_unique<NeoHookeanTerm>(b->mesh, mu, lambda);
    Vector deformed = b->mesh.positions();
    for (int n = 0; n < b->mesh.nodeCount(); ++n) deformed.segment<3>(3 * n) = F * b->mesh.points.col(n);
    ConstraintSet constraints(b->mesh);
    constraints.fixAt(b->mesh.region("boundary").nodes, deformed, "stretch");
    b->finish(constraints, {b->elastic.get()});
    return b;
  }

 private:
  void finish(ConstraintSet& constraints, std::vector<const EnergyTerm*> terms) {
    map = constraints.build();
    system = std::make_unique<ReducedSystem>(std::move(terms), map);
    start = map.reduce(mesh.positions());
  }
};

}  // namespace sutura::test
