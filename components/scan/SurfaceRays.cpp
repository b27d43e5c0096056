#include "components/scan/SurfaceRays.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sutura::scan {

SurfaceRays::SurfaceRays(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  const int n = static_cast<int>(triangles_.size());
  order_.resize(n);
  std::vector<Vec3> centroids(n);
  for (int t = 0; t < n; ++t) {
    order_[t] = t;
    const auto& tri = triangles_[t];
    centroids[t] = (vertices_[tri[0]] + vertices_[tri[1]] + vertices_[tri[2]]) / 3.0;
  }
  nodes_.reserve(2 * n / 4 + 2);
  if (n > 0) build(0, n, centroids);
}

int SurfaceRays::build(int first, int count, std::vector<Vec3>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Box box{Vec3::Constant(std::numeric_limits<double>::infinity()),
          Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (int q = first; q < first + count; ++q)
    for (int v : triangles_[order_[q]]) {
      box.lo = box.lo.cwiseMin(vertices_[v]);
      box.hi = box.hi.cwiseMax(vertices_[v]);
    }
  nodes_[index].box = box;
  if (count <= 4) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (box.hi - box.lo).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  const int left = build(first, half, centroids);
  const int right = build(first + half, count - half, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

std::vector<SurfaceRays::Hit> SurfaceRays::hits(const Vec3& o, const Vec3& u, double merge) const {
  std::vector<Hit> found;
  if (nodes_.empty()) return found;
  const Vec3 inv(1.0 / u.x(), 1.0 / u.y(), 1.0 / u.z());
  auto boxHit = [&](const Box& b) {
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
    const BvhNode& node = nodes_[stack[--top]];
    if (!boxHit(node.box)) continue;
    if (node.left >= 0) {
      if (top + 2 > 128) continue;  // depth beyond any balanced tree of int-indexed triangles
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (int q = node.first; q < node.first + node.count; ++q) {
      const int t = order_[q];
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
