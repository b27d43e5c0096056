#include "components/scan/TriangleTree.h"

#include <algorithm>
#include <limits>

namespace sutura::scan {
namespace {

int build(TriangleTree& tree, const std::vector<Vec3>& vertices,
          const std::vector<std::array<int, 3>>& triangles, const std::vector<Vec3>& centroids, int first,
          int count) {
  const int index = static_cast<int>(tree.nodes.size());
  tree.nodes.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int q = first; q < first + count; ++q)
    for (int v : triangles[tree.order[q]]) {
      lo = lo.cwiseMin(vertices[v]);
      hi = hi.cwiseMax(vertices[v]);
    }
  tree.nodes[index].lo = lo;
  tree.nodes[index].hi = hi;
  if (count <= 4) {
    tree.nodes[index].first = first;
    tree.nodes[index].count = count;
    return index;
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(tree.order.begin() + first, tree.order.begin() + first + half,
                   tree.order.begin() + first + count,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  const int left = build(tree, vertices, triangles, centroids, first, half);
  const int right = build(tree, vertices, triangles, centroids, first + half, count - half);
  tree.nodes[index].left = left;
  tree.nodes[index].right = right;
  return index;
}

}  // namespace

TriangleTree buildTriangleTree(const std::vector<Vec3>& vertices,
                               const std::vector<std::array<int, 3>>& triangles) {
  TriangleTree tree;
  const int n = static_cast<int>(triangles.size());
  tree.order.resize(n);
  std::vector<Vec3> centroids(n);
  for (int t = 0; t < n; ++t) {
    tree.order[t] = t;
    const auto& tri = triangles[t];
    centroids[t] = (vertices[tri[0]] + vertices[tri[1]] + vertices[tri[2]]) / 3.0;
  }
  tree.nodes.reserve(n / 2 + 2);
  if (n > 0) build(tree, vertices, triangles, centroids, 0, n);
  return tree;
}

}  // namespace sutura::scan
