#pragma once
// Helpers for the constraint-component tests: a mesh provider holding any TetMesh, two
// boxes in one mesh (non-matching interfaces for stick conditions), random unknowns.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "framework/core/Component.h"
#include "framework/core/Scene.h"
#include "framework/mechanics/ConstraintComponent.h"
#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/MeshProvider.h"
#include "framework/mechanics/mesh/BoxMesh.h"

namespace sutura::test {

// <TestMesh>: a mesh set from C++ before init.
class TestMesh : public Component, public MeshProvider {
 public:
  TetMesh value;
  const TetMesh& mesh() const override { return value; }
};

// Box A = [0,L]^3 in (na, na, na) cells, box B = [dx, L+dx] x [0,L] x [L, 2L] in (nb, nb, 1),
// not connected; regions prefixed "a_" and "b_".
inline TetMesh twoBoxes(double L, int na, int nb, double dx = 0.0) {
  const TetMesh a = mesh::makeBoxMesh(Vec3::Zero(), Vec3(L, L, L), {na, na, na});
  const TetMesh b = mesh::makeBoxMesh(Vec3(dx, 0, L), Vec3(L, L, L), {nb, nb, 1});
  TetMesh m;
  m.points.resize(3, a.nodeCount() + b.nodeCount());
  m.points << a.points, b.points;
  m.tets = a.tets;
  const int off = a.nodeCount(), toff = a.tetCount();
  for (auto t : b.tets) {
    for (int& n : t) n += off;
    m.tets.push_back(t);
  }
  for (auto [name, r] : a.regions) {
    r.name = "a_" + name;
    m.addRegion(r);
  }
  for (auto [name, r] : b.regions) {
    r.name = "b_" + name;
    for (int& t : r.tets) t += toff;
    for (auto& tri : r.triangles)
      for (int& n : tri) n += off;
    for (auto& e : r.edges)
      for (int& n : e) n += off;
    for (int& n : r.nodes) n += off;
    m.addRegion(r);
  }
  return m;
}

using Fields = std::vector<std::pair<std::string, std::string>>;

// A scene with a TestMesh "mesh" and the given constraint components (type, fields; the
// mesh link is added), linked and initialised.
struct ConstraintScene {
  std::unique_ptr<Scene> scene = std::make_unique<Scene>();
  TestMesh* mesh = nullptr;
  std::vector<Component*> components;

  ConstraintScene(TetMesh m, const std::vector<std::pair<std::string, Fields>>& constraints) {
    mesh = dynamic_cast<TestMesh*>(&scene->create(scene->root(), "TestMesh", {{"name", "mesh"}}));
    mesh->value = std::move(m);
    for (auto [type, fields] : constraints) {
      fields.insert(fields.begin(), {"mesh", "@mesh"});
      components.push_back(&scene->create(scene->root(), type, fields));
    }
    scene->linkAndInit();
  }
  // Every component's conditions on the mesh's own rest shape, composed.
  ConstraintSet build() const {
    ConstraintSet set(mesh->value);
    for (Component* c : components) dynamic_cast<ConstraintComponent*>(c)->addConditions(set, mesh->value);
    set.build();
    return set;
  }
};

inline Vector randomVector(int n, std::mt19937& rng, double scale = 0.05) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vector X(n);
  for (int i = 0; i < n; ++i) X[i] = u(rng);
  return X;
}

}  // namespace sutura::test

namespace sutura::test {
// Registered here, once per test program that includes this header.
SUTURA_REGISTER_COMPONENT(TestMesh, "TestMesh", "test", "A mesh set from C++ (tests only)");
}  // namespace sutura::test
