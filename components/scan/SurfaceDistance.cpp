#include "components/scan/SurfaceDistance.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace sutura::scan {
namespace {

// The point of segment [a, b] nearest p, as the weight of b.
double segmentWeight(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  return len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
}

TrianglePoint fromWeights(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double wa, double wb,
                          double wc) {
  TrianglePoint r;
  r.weights = {wa, wb, wc};
  // Vertices and edges exactly (no round-off from weights of 0 and 1).
  if (wb == 0 && wc == 0)
    r.point = a;
  else if (wa == 0 && wc == 0)
    r.point = b;
  else if (wa == 0 && wb == 0)
    r.point = c;
  else
    r.point = wa * a + wb * b + wc * c;
  r.squaredDistance = (p - r.point).squaredNorm();
  return r;
}

}  // namespace

TrianglePoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return fromWeights(p, a, b, c, 1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return fromWeights(p, a, b, c, 0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return fromWeights(p, a, b, c, 1 - v, v, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return fromWeights(p, a, b, c, 0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return fromWeights(p, a, b, c, 1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return fromWeights(p, a, b, c, 0, 1 - w, w);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {
    // A collapsed (collinear) triangle: the nearest of its three edges.
    const double wab = segmentWeight(p, a, b), wbc = segmentWeight(p, b, c), wca = segmentWeight(p, c, a);
    TrianglePoint e[3] = {fromWeights(p, a, b, c, 1 - wab, wab, 0), fromWeights(p, a, b, c, 0, 1 - wbc, wbc),
                          fromWeights(p, a, b, c, wca, 0, 1 - wca)};
    return *std::min_element(e, e + 3, [](const TrianglePoint& x, const TrianglePoint& y) {
      return x.squaredDistance < y.squaredDistance;
    });
  }
  const double v = vb / sum, w = vc / sum;
  return fromWeights(p, a, b, c, 1 - v - w, v, w);
}

SurfaceDistance::SurfaceDistance(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles)
    : vertices_(std::move(vertices)),
      triangles_(std::move(triangles)),
      tree_(buildTriangleTree(vertices_, triangles_)) {
  pseudoNormals();
}

void SurfaceDistance::pseudoNormals() {
  const int n = static_cast<int>(triangles_.size());
  faceNormal_.resize(n);
  edgeNormal_.resize(n);
  edgeOnBoundary_.resize(n);
  vertexNormal_.assign(vertices_.size(), Vec3::Zero());
  vertexOnBoundary_.assign(vertices_.size(), 0);
  for (int t = 0; t < n; ++t) {
    const auto& tri = triangles_[t];
    const Vec3 cross = (vertices_[tri[1]] - vertices_[tri[0]]).cross(vertices_[tri[2]] - vertices_[tri[0]]);
    const double area2 = cross.norm();
    faceNormal_[t] = area2 > 0 ? Vec3(cross / area2) : Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = vertices_[tri[(k + 1) % 3]] - vertices_[tri[k]];
      const Vec3 e2 = vertices_[tri[(k + 2) % 3]] - vertices_[tri[k]];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));  // the corner's angle, robustly
      vertexNormal_[tri[k]] += angle * faceNormal_[t];
    }
  }
  // Edges: the triangles on each undirected edge, by sorting (an edge of one triangle is on
  // the boundary). The two faces of an edge meet it at the angle pi each: equal weights.
  std::vector<std::pair<std::uint64_t, int>> edges;
  edges.reserve(3 * static_cast<size_t>(n));
  for (int t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = static_cast<std::uint32_t>(triangles_[t][k]);
      const std::uint64_t b = static_cast<std::uint32_t>(triangles_[t][(k + 1) % 3]);
      edges.push_back({std::min(a, b) << 32 | std::max(a, b), 3 * t + k});
    }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    Vec3 sum = Vec3::Zero();
    for (; j < edges.size() && edges[j].first == edges[i].first; ++j) sum += faceNormal_[edges[j].second / 3];
    const bool boundary = j - i == 1;
    for (size_t q = i; q < j; ++q) {
      const int t = edges[q].second / 3, k = edges[q].second % 3;
      edgeNormal_[t][k] = sum;
      edgeOnBoundary_[t][k] = boundary;
      if (boundary) vertexOnBoundary_[triangles_[t][k]] = vertexOnBoundary_[triangles_[t][(k + 1) % 3]] = 1;
    }
    i = j;
  }
}

SurfaceDistance::Nearest SurfaceDistance::nearest(const Vec3& p) const {
  Nearest found;
  if (tree_.nodes.empty()) return found;
  auto boxDistance2 = [&](const TriangleTree::Node& b) {
    return (b.lo - p).cwiseMax(p - b.hi).cwiseMax(0.0).squaredNorm();
  };
  // Boxes are skipped only when farther than the best by more than round-off can explain,
  // so the distance found is the smallest over all triangles, as computed triangle by triangle.
  const double slack = 1e-9 * (tree_.nodes[0].hi - tree_.nodes[0].lo).norm();
  double best = std::numeric_limits<double>::infinity(), bound = best;
  TrianglePoint bestPoint{};
  int bestTriangle = -1;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const TriangleTree::Node& node = tree_.nodes[stack[--top]];
    if (boxDistance2(node) > bound) continue;
    if (node.left >= 0) {
      const double dl = boxDistance2(tree_.nodes[node.left]), dr = boxDistance2(tree_.nodes[node.right]);
      const bool leftFirst = dl <= dr;
      if (top + 2 > 128) continue;  // deeper than any median-split tree of int-indexed triangles
      stack[top++] = leftFirst ? node.right : node.left;
      stack[top++] = leftFirst ? node.left : node.right;
      continue;
    }
    for (int q = node.first; q < node.first + node.count; ++q) {
      const int t = tree_.order[q];
      const auto& tri = triangles_[t];
      const TrianglePoint c =
          closestPointOnTriangle(p, vertices_[tri[0]], vertices_[tri[1]], vertices_[tri[2]]);
      if (c.squaredDistance < best || (c.squaredDistance == best && t < bestTriangle)) {
        best = c.squaredDistance;
        bestPoint = c;
        bestTriangle = t;
        const double reach = std::sqrt(best) + slack;
        bound = reach * reach;
      }
    }
  }
  found.distance = std::sqrt(best);
  found.point = bestPoint.point;
  found.triangle = bestTriangle;
  // The nearest feature: weights within round-off of 0 count as 0.
  const auto& w = bestPoint.weights;
  constexpr double zero = 1e-12;
  const int zeros = (w[0] <= zero) + (w[1] <= zero) + (w[2] <= zero);
  const auto& tri = triangles_[bestTriangle];
  Vec3 normal;
  if (zeros >= 2) {
    const int k = static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
    found.feature = Feature::Vertex;
    normal = vertexNormal_[tri[k]];
    found.onBoundary = vertexOnBoundary_[tri[k]] != 0;
  } else if (zeros == 1) {
    const int opposite = w[0] <= zero ? 0 : w[1] <= zero ? 1 : 2;
    const int edge = (opposite + 1) % 3;  // edge k runs from corner k to corner k + 1
    found.feature = Feature::Edge;
    normal = edgeNormal_[bestTriangle][edge];
    found.onBoundary = edgeOnBoundary_[bestTriangle][edge];
  } else {
    found.feature = Feature::Face;
    normal = faceNormal_[bestTriangle];
  }
  found.signedDistance = (p - found.point).dot(normal) >= 0 ? found.distance : -found.distance;
  return found;
}

}  // namespace sutura::scan
