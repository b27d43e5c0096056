#include "framework/mechanics/mesh/NodeTets.h"

#include <algorithm>

namespace sutura::mesh {

NodeTets::NodeTets(const TetMesh& mesh) : mesh_(mesh), start_(mesh.nodeCount() + 1, 0) {
  const int nodes = mesh.nodeCount();
  for (const auto& tet : mesh.tets)
    for (int v : tet)
      if (v >= 0 && v < nodes) ++start_[v + 1];
  for (int n = 0; n < nodes; ++n) start_[n + 1] += start_[n];
  tets_.resize(start_[nodes]);
  std::vector<int> next(start_.begin(), start_.end() - 1);
  for (int t = 0; t < mesh.tetCount(); ++t)
    for (int v : mesh.tets[t])
      // A node listed twice in one (degenerate) tetrahedron is counted once per listing.
      if (v >= 0 && v < nodes) tets_[next[v]++] = t;
}

namespace {
template <std::size_t N>
bool distinctNodes(const std::array<int, N>& nodes) {
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = i + 1; j < N; ++j)
      if (nodes[i] == nodes[j]) return false;
  return true;
}
}  // namespace

bool NodeTets::holds(int tet, const int* nodes, int count) const {
  const auto& v = mesh_.tets[tet];
  for (int i = 0; i < count; ++i)
    if (std::find(v.begin(), v.end(), nodes[i]) == v.end()) return false;
  return true;
}

int NodeTets::faceUse(const std::array<int, 3>& face) const {
  for (int v : face)
    if (v < 0 || v >= mesh_.nodeCount()) return 0;
  if (!distinctNodes(face)) return 0;  // the face of no proper tetrahedron
  int use = 0, last = -1;
  for (int q = start_[face[0]]; q < start_[face[0] + 1]; ++q)
    if (tets_[q] != last && holds(tets_[q], face.data(), 3)) {
      ++use;
      last = tets_[q];
    }
  return use;
}

int NodeTets::tetWithNodes(const std::array<int, 4>& nodes) const {
  for (int v : nodes)
    if (v < 0 || v >= mesh_.nodeCount()) return -1;
  if (!distinctNodes(nodes)) return -1;
  for (int q = start_[nodes[0]]; q < start_[nodes[0] + 1]; ++q)
    if (holds(tets_[q], nodes.data(), 4)) return tets_[q];
  return -1;
}

}  // namespace sutura::mesh
