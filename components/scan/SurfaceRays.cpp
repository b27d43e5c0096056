#include "components/scan/SurfaceRays.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sutura::scan {

SurfaceRays::SurfaceRays(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles)
    : vertices_(std::move(vertices)),
      triangles_(std::move(triangles)),
      tree_(buildTriangleTree(vertices_, triangles_)) {}

std::vector<SurfaceRays::Hit> SurfaceRays::hits(const Vec3& o, const Vec3& u, double merge) const {
  std::vector<Hit> found;
  if (tree_.nodes.empty()) return found;
  const Vec3 inv(1.0 / u.x(), 1.0 / u.y(), 1.0 / u.z());
  auto boxHit = [&](const TriangleTree::Node& b) {
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      double lo = (b.lo[a] - o[a]) * inv[a], hi = (b.hi[a] - o[a]) * inv[a];
      if (std::isnan(lo) || std::isnan(hi)) {  // u[a] == 0 and o on a face's plane
        if (o[a] < b.lo[a] || o[a] > b.hi[a]) return false;
        continue;
      }
      if (lo > hi) std::swap(lo, hi);
      t0 = std::max(t0, lo);
      t1 = std::min(t1, hi);
    }
    // A little slack so that a ray through a box's face is not lost to round-off.
    return t0 <= t1 * (1 + 1e-12) + 1e-300;
  };
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const TriangleTree::Node& node = tree_.nodes[stack[--top]];
    if (!boxHit(node)) continue;
    if (node.left >= 0) {
      if (top + 2 > 128) continue;  // depth beyond any balanced tree of int-indexed triangles
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (int q = node.first; q < node.first + node.count; ++q) {
      const int t = tree_.order[q];
      const auto& tri = triangles_[t];
      const Vec3 &a = vertices_[tri[0]], &b = vertices_[tri[1]], &c = vertices_[tri[2]];
      const Vec3 e1 = b - a, e2 = c - a;
      const Vec3 p = u.cross(e2);
      const double det = e1.dot(p);
      if (det == 0) continue;  // parallel to the triangle
      const double invDet = 1.0 / det;
      const Vec3 s = o - a;
      // Closed barycentric tests (>= 0) with a relative slack: a ray through a shared edge
      // hits both triangles (merged below) rather than neither.
      constexpr double eps = 1e-12;
      const double w1 = s.dot(p) * invDet;
      if (w1 < -eps || w1 > 1 + eps) continue;
      const Vec3 qv = s.cross(e1);
      const double w2 = u.dot(qv) * invDet;
      if (w2 < -eps || w1 + w2 > 1 + eps) continue;
      const double dist = e2.dot(qv) * invDet;
      if (dist <= 0) continue;
      const Vec3 normal = e1.cross(e2);
      found.push_back({dist, t, u.dot(normal) / normal.norm()});
    }
  }
  std::sort(found.begin(), found.end(), [](const Hit& x, const Hit& y) { return x.t < y.t; });
  std::vector<Hit> merged;
  for (const Hit& h : found)
    if (merged.empty() || h.t - merged.back().t > merge) merged.push_back(h);
  return merged;
}

}  // namespace sutura::scan
