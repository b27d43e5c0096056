#pragma once
// The tetrahedra around each node of a mesh (compressed rows, built by two counting passes),
// so that the tetrahedra holding a given face, or a given set of four nodes, are found among
// the few around one of its nodes: linear in the mesh, where a map keyed by sorted faces
// costs a tree search with its cache misses per face.
#include <array>
#include <vector>

#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

class NodeTets {
 public:
  explicit NodeTets(const TetMesh& mesh);

  // How many tetrahedra have the three nodes of `face` among their four (0 for a node
  // outside the mesh or a repeated node): 1 on the boundary, 2 inside the body.
  int faceUse(const std::array<int, 3>& face) const;
  // The first tetrahedron (lowest index) whose four nodes are `nodes` in any order, or -1
  // (also for a node outside the mesh or a repeated node).
  int tetWithNodes(const std::array<int, 4>& nodes) const;

 private:
  bool holds(int tet, const int* nodes, int count) const;
  const TetMesh& mesh_;
  std::vector<int> start_;  // node n's tetrahedra: tets_[start_[n] .. start_[n + 1]), increasing
  std::vector<int> tets_;
};

}  // namespace sutura::mesh
