#include "components/scan/SurfaceTopology.h"

#include <algorithm>
#include <array>
#include <cmath>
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

// Vertices closer than `tolerance` to an earlier kept vertex become that vertex (the first
// within reach, in index order, so the result does not depend on sorting); returns how many
// were merged. The candidates of a vertex are those within `tolerance` of it in x, a short
// run of the vertices sorted by x.
int mergeNearVertices(TriangleSurface& s, double tolerance) {
  const int n = static_cast<int>(s.vertices.size());
  std::vector<int> target(n);
  std::iota(target.begin(), target.end(), 0);
  std::vector<int> order(n), position(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return s.vertices[a].x() < s.vertices[b].x() || (s.vertices[a].x() == s.vertices[b].x() && a < b);
  });
  for (int k = 0; k < n; ++k) position[order[k]] = k;
  int merged = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3& p = s.vertices[i];
    int best = -1;
    auto consider = [&](int j) {
      if (j < i && target[j] == j && (best < 0 || j < best) && (s.vertices[j] - p).norm() <= tolerance)
        best = j;
    };
    for (int k = position[i] - 1; k >= 0 && p.x() - s.vertices[order[k]].x() <= tolerance; --k)
      consider(order[k]);
    for (int k = position[i] + 1; k < n && s.vertices[order[k]].x() - p.x() <= tolerance; ++k)
      consider(order[k]);
    if (best >= 0) {
      target[i] = best;
      ++merged;
    }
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
  if (mergedVertices > 0) {
    char what[200];
    std::snprintf(
        what, sizeof what,
        "vertices merged into another within %.3g (file units: %g of the scan's size, the diagonal of "
        "its bounding box)",
        mergeTolerance, kMergeTolerance);
    add(mergedVertices, what);
  }
  add(droppedTriangles, "collapsed triangles dropped");
  add(flippedTriangles, "triangles flipped to agree with their neighbours' orientation");
  return s;
}

double surfaceSize(const TriangleSurface& s) {
  if (s.vertices.empty()) return 0;
  Vec3 lo = s.vertices.front(), hi = lo;
  for (const Vec3& p : s.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

SurfaceRepairs checkAndRepairSurface(TriangleSurface& s) {
  SurfaceRepairs r;
  r.mergeTolerance = kMergeTolerance * surfaceSize(s);
  r.mergedVertices = mergeNearVertices(s, r.mergeTolerance);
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

std::vector<BoundaryLoop> boundaryLoops(const TriangleSurface& s) {
  // Half-edges a -> b of every triangle, sorted; a boundary half-edge has no twin b -> a.
  auto directed = [](int a, int b) {
    return static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint32_t>(b);
  };
  std::vector<std::pair<std::uint64_t, int>> halves;  // directed (a, b) -> triangle
  halves.reserve(3 * s.triangles.size());
  for (int t = 0; t < static_cast<int>(s.triangles.size()); ++t)
    for (int e = 0; e < 3; ++e)
      halves.emplace_back(directed(s.triangles[t][e], s.triangles[t][(e + 1) % 3]), t);
  std::sort(halves.begin(), halves.end());
  auto triangleOf = [&](int a, int b) {  // -1: no triangle runs a -> b
    const std::uint64_t key = directed(a, b);
    const auto it = std::lower_bound(halves.begin(), halves.end(), std::pair<std::uint64_t, int>(key, -1));
    return it != halves.end() && it->first == key ? it->second : -1;
  };
  std::vector<std::pair<int, int>> starts;  // boundary half-edges, in triangle order
  for (const auto& tri : s.triangles)
    for (int e = 0; e < 3; ++e)
      if (triangleOf(tri[(e + 1) % 3], tri[e]) < 0) starts.emplace_back(tri[e], tri[(e + 1) % 3]);
  std::unordered_map<std::uint64_t, char> done;
  done.reserve(starts.size());
  auto third = [&](int t, int a, int b) {
    for (int v : s.triangles[t])
      if (v != a && v != b) return v;
    return a;
  };
  std::vector<BoundaryLoop> loops;
  const std::size_t limit = 3 * s.triangles.size() + 3;
  for (const auto& [a0, b0] : starts) {
    if (done.count(directed(a0, b0))) continue;
    BoundaryLoop loop;
    int a = a0, b = b0;
    for (std::size_t step = 0; step < limit; ++step) {
      done[directed(a, b)] = 1;
      loop.vertices.push_back(a);
      loop.length += (s.vertices[b] - s.vertices[a]).norm();
      // Turn about b through the triangles of its fan, from the one of a -> b, to the
      // boundary half-edge that leaves b: the loop follows the sheet through a vertex where
      // two fans touch.
      int t = triangleOf(a, b), from = a;
      int next = third(t, from, b);
      for (std::size_t turn = 0; turn < limit; ++turn) {
        const int twin = triangleOf(next, b);
        if (twin < 0) break;  // b -> next is on the boundary
        from = next;
        t = twin;
        next = third(t, from, b);
      }
      a = b;
      b = next;
      if (a == a0 && b == b0) break;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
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
