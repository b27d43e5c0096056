#pragma once
// A bounding-volume hierarchy over the triangles of a surface: axis-aligned boxes, split at
// the median centroid along the box's longest side, at most 4 triangles a leaf. The queries
// that walk it (every crossing of a ray: SurfaceRays; the nearest point: SurfaceDistance) are
// its users'; the tree itself is only the boxes and the order of the triangles.
#include <array>
#include <vector>

#include "framework/base/Types.h"

namespace sutura::scan {

struct TriangleTree {
  struct Node {
    Vec3 lo, hi;                // the box of the node's triangles
    int left = -1, right = -1;  // children; -1 for a leaf
    int first = 0, count = 0;   // a leaf's range in `order`
  };
  std::vector<int> order;   // triangle indices; each leaf holds a range of them
  std::vector<Node> nodes;  // nodes[0] is the root; empty for a surface without triangles
};

TriangleTree buildTriangleTree(const std::vector<Vec3>& vertices,
                               const std::vector<std::array<int, 3>>& triangles);

}  // namespace sutura::scan
