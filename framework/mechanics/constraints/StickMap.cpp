#include "framework/mechanics/constraints/StickMap.h"

#include <algorithm>
#include <limits>
#include <unordered_set>

namespace sutura::constraints {

double closestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return 0.0;
  return std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
}

std::array<double, 3> closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection §5.1.5: Voronoi regions of vertices, edges, face.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) {  // degenerate triangle: the best of its edges
    std::array<double, 3> best{1, 0, 0};
    double bestD = (p - a).squaredNorm();
    const Vec3 v[3] = {a, b, c};
    for (int e = 0; e < 3; ++e) {
      const int i = e, j = (e + 1) % 3;
      const double t = closestPointOnSegment(p, v[i], v[j]);
      const double d = (p - ((1 - t) * v[i] + t * v[j])).squaredNorm();
      if (d < bestD) {
        bestD = d;
        best = {0, 0, 0};
        best[i] = 1 - t;
        best[j] = t;
      }
    }
    return best;
  }
  const double v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

namespace {

template <int K>
FollowPoint makeFollow(int node, int element, const std::array<int, K>& nodes, const std::array<double, K>& w,
                       const Eigen::Matrix3Xd& points) {
  FollowPoint f;
  f.node = node;
  f.element = element;
  double sum = 0;
  for (int j = 0; j < K; ++j)
    if (w[j] > 1e-12) sum += w[j];
  Vec3 q = Vec3::Zero();
  for (int j = 0; j < K; ++j) {
    if (!(w[j] > 1e-12)) continue;
    f.masters[f.count] = nodes[j];
    f.weights[f.count] = w[j] / sum;
    q += f.weights[f.count] * points.col(nodes[j]);
    ++f.count;
  }
  f.distance = (points.col(node) - q).norm();
  return f;
}

template <int K, class Closest>
std::vector<FollowPoint> stick(const std::vector<int>& slaveNodes,
                               const std::vector<std::array<int, K>>& elements,
                               const Eigen::Matrix3Xd& points, Closest closest) {
  std::unordered_set<int> masterNodes;
  std::vector<Eigen::AlignedBox3d> boxes(elements.size());
  for (size_t e = 0; e < elements.size(); ++e)
    for (int n : elements[e]) {
      masterNodes.insert(n);
      boxes[e].extend(points.col(n));
    }
  std::vector<FollowPoint> out;
  if (elements.empty()) return out;
  for (int node : slaveNodes) {
    if (masterNodes.count(node)) continue;
    const Vec3 p = points.col(node);
    double best = std::numeric_limits<double>::infinity();
    int bestElement = -1;
    std::array<double, K> bestWeights{};
    for (size_t e = 0; e < elements.size(); ++e) {
      if (boxes[e].squaredExteriorDistance(p) > best) continue;  // cannot be nearer
      const std::array<double, K> w = closest(p, elements[e]);
      Vec3 q = Vec3::Zero();
      for (int j = 0; j < K; ++j) q += w[j] * points.col(elements[e][j]);
      const double d = (p - q).squaredNorm();
      if (d < best) {
        best = d;
        bestElement = static_cast<int>(e);
        bestWeights = w;
      }
    }
    out.push_back(makeFollow<K>(node, bestElement, elements[bestElement], bestWeights, points));
  }
  return out;
}

}  // namespace

std::vector<FollowPoint> stickToTriangles(const std::vector<int>& slaveNodes,
                                          const std::vector<std::array<int, 3>>& masterTriangles,
                                          const Eigen::Matrix3Xd& points) {
  return stick<3>(slaveNodes, masterTriangles, points, [&](const Vec3& p, const std::array<int, 3>& t) {
    return closestPointOnTriangle(p, points.col(t[0]), points.col(t[1]), points.col(t[2]));
  });
}

std::vector<FollowPoint> stickToEdges(const std::vector<int>& slaveNodes,
                                      const std::vector<std::array<int, 2>>& masterEdges,
                                      const Eigen::Matrix3Xd& points) {
  return stick<2>(slaveNodes, masterEdges, points, [&](const Vec3& p, const std::array<int, 2>& e) {
    const double t = closestPointOnSegment(p, points.col(e[0]), points.col(e[1]));
    return std::array<double, 2>{1 - t, t};
  });
}

}  // namespace sutura::constraints
