// NodeTets (framework/mechanics/mesh/NodeTets.h): face use and tetrahedron lookup against a
// brute-force search over every tetrahedron, on a box and on the shipped Gmsh breast mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>

#include "framework/mechanics/mesh/BoxMesh.h"
#include "framework/mechanics/mesh/GmshReader.h"
#include "framework/mechanics/mesh/NodeTets.h"
#include "tests/support/TestPaths.h"

namespace sutura {
namespace {

template <std::size_t N>
bool among(const std::array<int, N>& nodes, const std::array<int, 4>& tet) {
  return std::all_of(nodes.begin(), nodes.end(),
                     [&](int v) { return std::find(tet.begin(), tet.end(), v) != tet.end(); });
}

int bruteFaceUse(const TetMesh& m, const std::array<int, 3>& f) {
  return static_cast<int>(
      std::count_if(m.tets.begin(), m.tets.end(), [&](const auto& t) { return among(f, t); }));
}

int bruteTet(const TetMesh& m, const std::array<int, 4>& n) {
  for (int t = 0; t < m.tetCount(); ++t)
    if (among(n, m.tets[t])) return t;
  return -1;
}

void checkAgainstBruteForce(const TetMesh& m, int samples) {
  const mesh::NodeTets index(m);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> tet(0, m.tetCount() - 1), node(0, m.nodeCount() - 1), local(0, 3);
  int boundary = 0, inside = 0;
  for (int s = 0; s < samples; ++s) {
    const auto& v = m.tets[tet(rng)];
    // A face of a tetrahedron, in some order: used once (boundary) or twice (inside).
    const int skip = local(rng);
    std::array<int, 3> face{};
    for (int a = 0, k = 0; a < 4; ++a)
      if (a != skip) face[k++] = v[a];
    std::shuffle(face.begin(), face.end(), rng);
    const int use = index.faceUse(face);
    ASSERT_EQ(use, bruteFaceUse(m, face));
    boundary += use == 1;
    inside += use == 2;
    // Its four nodes, shuffled, name it (or an identical earlier one).
    std::array<int, 4> nodes = v;
    std::shuffle(nodes.begin(), nodes.end(), rng);
    ASSERT_EQ(index.tetWithNodes(nodes), bruteTet(m, nodes));
    // Random triples and quadruples: mostly faces and tetrahedra of none.
    const std::array<int, 3> any3{node(rng), node(rng), node(rng)};
    ASSERT_EQ(index.faceUse(any3),
              any3[0] == any3[1] || any3[1] == any3[2] || any3[0] == any3[2] ? 0 : bruteFaceUse(m, any3));
    const std::array<int, 4> any4{v[0], v[1], v[2], node(rng)};
    if (any4[3] != v[0] && any4[3] != v[1] && any4[3] != v[2]) {
      ASSERT_EQ(index.tetWithNodes(any4), bruteTet(m, any4));
    }
  }
  EXPECT_GT(boundary, 0);
  EXPECT_GT(inside, 0);
  // Nodes outside the mesh and repeated nodes name nothing.
  EXPECT_EQ(index.faceUse({-1, 0, 1}), 0);
  EXPECT_EQ(index.faceUse({0, 1, m.nodeCount()}), 0);
  const auto& t0 = m.tets[0];
  EXPECT_EQ(index.faceUse({t0[0], t0[0], t0[1]}), 0);
  EXPECT_EQ(index.tetWithNodes({t0[0], t0[1], t0[2], t0[2]}), -1);
  EXPECT_EQ(index.tetWithNodes({t0[0], t0[1], t0[2], m.nodeCount()}), -1);
  EXPECT_EQ(index.tetWithNodes(t0), 0);
}

TEST(NodeTets, BoxFacesAndTetrahedraAsABruteForceSearchFindsThem) {
  checkAgainstBruteForce(mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.3, 0.2, 0.1), {5, 4, 3}), 400);
}

TEST(NodeTets, GmshBreastMeshFacesAndTetrahedraAsABruteForceSearchFindsThem) {
  checkAgainstBruteForce(mesh::readGmsh(test::dataPath("meshes/breast_symmetric.msh")), 150);
}

}  // namespace
}  // namespace sutura
