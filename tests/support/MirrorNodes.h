#pragma once
// The node at each node's mirror position x -> -x in a mesh (-1 when none), positions
// matched to 1e-9 m: for tests of mirror-symmetric meshes and solutions.
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "framework/mechanics/TetMesh.h"

namespace sutura::test {

inline std::vector<int> mirrorNodes(const TetMesh& m) {
  std::map<std::array<long long, 3>, int> byPosition;
  auto key = [](const Vec3& p) {
    return std::array<long long, 3>{std::llround(p.x() * 1e9), std::llround(p.y() * 1e9),
                                    std::llround(p.z() * 1e9)};
  };
  for (int g = 0; g < m.nodeCount(); ++g) byPosition[key(m.points.col(g))] = g;
  std::vector<int> mirror(m.nodeCount(), -1);
  for (int g = 0; g < m.nodeCount(); ++g) {
    Vec3 p = m.points.col(g);
    p.x() = -p.x();
    if (auto it = byPosition.find(key(p)); it != byPosition.end()) mirror[g] = it->second;
  }
  return mirror;
}

}  // namespace sutura::test
