#include "components/scan/SurfaceTopology.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <unordered_map>
#include <vector>

#include <Eigen/Eigenvalues>

#include "framework/base/Error.h"

namespace sutura::scan {
namespace {

std::string at(const Vec3& p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return b;
}

// Vertices at bit-identical positions become one (the first); returns how many were merged.
int mergeRepeatedVertices(TriangleSurface& s) {
  const int n = static_cast<int>(s.vertices.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int i) {
    return std::array<double, 3>{s.vertices[i].x(), s.vertices[i].y(), s.vertices[i].z()};
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> target(n);
  std::iota(target.begin(), target.end(), 0);
  int merged = 0;
  for (int k = 1; k < n; ++k)
    if (key(order[k]) == key(order[k - 1])) {
      target[order[k]] = target[order[k - 1]];
      ++merged;
    }
  if (merged == 0) return 0;
  std::vector<int> renumber(n, -1);
  std::vector<Vec3> kept;
  for (int i = 0; i < n; ++i)
    if (target[i] == i) {
      renumber[i] = static_cast<int>(kept.size());
      kept.push_back(s.vertices[i]);
    }
  for (auto& t : s.triangles)
    for (int& v : t) v = renumber[target[v]];
  s.vertices = std::move(kept);
  return merged;
}

int dropCollapsedTriangles(TriangleSurface& s) {
  const std::size_t before = s.triangles.size();
  std::erase_if(s.triangles,
                [](const std::array<int, 3>& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; });
  return static_cast<int>(before - s.triangles.size());
}

std::uint64_t edgeKey(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return lo << 32 | hi;
}

// +1 when triangle t runs a -> b, -1 when b -> a.
int direction(const std::array<int, 3>& t, int a, int b) {
  for (int e = 0; e < 3; ++e) {
    if (t[e] == a && t[(e + 1) % 3] == b) return 1;
    if (t[e] == b && t[(e + 1) % 3] == a) return -1;
  }
  return 0;
}

}  // namespace

std::string SurfaceRepairs::summary() const {
  std::string s;
  auto add = [&](int count, const std::string& what) {
    if (count > 0) s += (s.empty() ? "" : "; ") + std::to_string(count) + " " + what;
  };
  add(mergedVertices, "repeated vertices merged (distinct vertices at one position)");
  add(droppedTriangles, "collapsed triangles dropped");
  add(flippedTriangles, "triangles flipped to agree with their neighbours' orientation");
  return s;
}

SurfaceRepairs checkAndRepairSurface(TriangleSurface& s) {
  SurfaceRepairs r;
  r.mergedVertices = mergeRepeatedVertices(s);
  r.droppedTriangles = dropCollapsedTriangles(s);
  if (s.triangles.empty())
    throw MeshError("no triangle with three distinct corners", SourceLocation{s.file, 0});

  // The triangles of every edge; more than two is not a sheet.
  const int m = static_cast<int>(s.triangles.size());
  std::unordered_map<std::uint64_t, std::vector<int>> edges;
  edges.reserve(3 * static_cast<std::size_t>(m));
  for (int t = 0; t < m; ++t)
    for (int e = 0; e < 3; ++e) edges[edgeKey(s.triangles[t][e], s.triangles[t][(e + 1) % 3])].push_back(t);
  for (const auto& [key, tris] : edges)
    if (tris.size() > 2) {
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      throw MeshError("non-manifold edge: " + std::to_string(tris.size()) +
                          " triangles share the edge from " + at(s.vertices[a]) + " to " + at(s.vertices[b]) +
                          " (file coordinates); the skin must be one sheet: remove the extra triangles",
                      SourceLocation{s.file, 0});
    }

  // Orientation, piece by piece: a walk over shared edges gives each triangle the sign that
  // agrees with the piece's first; the minority is then flipped.
  std::vector<int> sign(m, 0), piece(m, -1);
  std::vector<int> queue;
  for (int start = 0; start < m; ++start) {
    if (piece[start] >= 0) continue;
    const int id = r.pieces++;
    int positive = 0, negative = 0;
    std::vector<int> members;
    piece[start] = id;
    sign[start] = 1;
    queue.assign(1, start);
    while (!queue.empty()) {
      const int t = queue.back();
      queue.pop_back();
      members.push_back(t);
      (sign[t] > 0 ? positive : negative)++;
      const auto& tri = s.triangles[t];
      for (int e = 0; e < 3; ++e) {
        const int a = tri[e], b = tri[(e + 1) % 3];
        for (int u : edges[edgeKey(a, b)]) {
          if (u == t) continue;
          // Consistent neighbours run a shared edge in opposite directions.
          const int wanted = -direction(tri, a, b) * sign[t] * direction(s.triangles[u], a, b);
          if (piece[u] < 0) {
            piece[u] = id;
            sign[u] = wanted;
            queue.push_back(u);
          } else if (sign[u] != wanted) {
            throw MeshError(
                "the surface cannot be oriented consistently (a band that turns over itself) near the "
                "edge from " +
                    at(s.vertices[a]) + " to " + at(s.vertices[b]) + " (file coordinates)",
                SourceLocation{s.file, 0});
          }
        }
      }
    }
    const int flip = positive >= negative ? -1 : 1;  // the minority's sign
    for (int t : members)
      if (sign[t] == flip) {
        std::swap(s.triangles[t][1], s.triangles[t][2]);
        ++r.flippedTriangles;
      }
  }
  return r;
}

std::vector<int> boundaryVertices(const TriangleSurface& s) {
  std::unordered_map<std::uint64_t, int> uses;
  for (const auto& t : s.triangles)
    for (int e = 0; e < 3; ++e) ++uses[edgeKey(t[e], t[(e + 1) % 3])];
  std::vector<char> onBoundary(s.vertices.size(), 0);
  for (const auto& [key, count] : uses)
    if (count == 1) onBoundary[key >> 32] = onBoundary[key & 0xffffffffu] = 1;
  std::vector<int> out;
  for (std::size_t v = 0; v < onBoundary.size(); ++v)
    if (onBoundary[v]) out.push_back(static_cast<int>(v));
  return out;
}

std::optional<FittedPlane> fitPlane(const std::vector<Vec3>& points) {
  if (points.size() < 3) return std::nullopt;
  FittedPlane plane;
  for (const Vec3& p : points) plane.point += p;
  plane.point /= static_cast<double>(points.size());
  Mat3 covariance = Mat3::Zero();
  for (const Vec3& p : points) covariance += (p - plane.point) * (p - plane.point).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(covariance);
  const Vec3 spread = eigen.eigenvalues();  // ascending
  // On one line: the two smallest spreads both vanish against the largest.
  if (!(spread(1) > 1e-12 * spread(2))) return std::nullopt;
  plane.normal = eigen.eigenvectors().col(0).normalized();
  plane.rmsDistance = std::sqrt(std::max(0.0, spread(0)) / static_cast<double>(points.size()));
  return plane;
}

}  // namespace sutura::scan
