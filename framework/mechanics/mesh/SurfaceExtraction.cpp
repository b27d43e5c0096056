#include "framework/mechanics/mesh/SurfaceExtraction.h"

#include <algorithm>
#include <numeric>

namespace sutura::mesh {
namespace {

// Face k of a positive tetrahedron, opposite vertex k, outward.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct Face {
  Triangle key;  // sorted nodes
  Triangle tri;  // oriented
};

Triangle sorted(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

template <class TetRange>
std::vector<Triangle> boundaryOf(const TetMesh& mesh, const TetRange& tets) {
  std::vector<Face> faces;
  faces.reserve(4 * tets.size());
  for (int t : tets) {
    const auto& v = mesh.tets[t];
    for (const auto& f : kFace) {
      Triangle tri{v[f[0]], v[f[1]], v[f[2]]};
      faces.push_back({sorted(tri), tri});
    }
  }
  // Stable: the result keeps tetrahedron order, which makes it reproducible.
  std::vector<int> order(faces.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return faces[a].key < faces[b].key; });
  std::vector<char> single(faces.size(), 0);
  for (size_t i = 0; i < order.size();) {
    size_t j = i + 1;
    while (j < order.size() && faces[order[j]].key == faces[order[i]].key) ++j;
    if (j == i + 1) single[order[i]] = 1;
    i = j;
  }
  std::vector<Triangle> out;
  for (size_t i = 0; i < faces.size(); ++i)
    if (single[i]) out.push_back(faces[i].tri);
  return out;
}

}  // namespace

std::vector<Triangle> boundaryOfTets(const TetMesh& mesh, const std::vector<int>& tets) {
  return boundaryOf(mesh, tets);
}

std::vector<Triangle> boundaryOfMesh(const TetMesh& mesh) {
  std::vector<int> all(mesh.tetCount());
  std::iota(all.begin(), all.end(), 0);
  return boundaryOf(mesh, all);
}

namespace {
struct BoundaryIndex {
  std::vector<std::pair<Triangle, Triangle>> sortedToOriented;  // sorted by key
  explicit BoundaryIndex(const TetMesh& mesh) {
    for (const auto& tri : boundaryOfMesh(mesh)) sortedToOriented.push_back({sorted(tri), tri});
    std::sort(sortedToOriented.begin(), sortedToOriented.end());
  }
  const Triangle* find(const Triangle& tri) const {
    const Triangle key = sorted(tri);
    auto it = std::lower_bound(sortedToOriented.begin(), sortedToOriented.end(), key,
                               [](const auto& entry, const Triangle& k) { return entry.first < k; });
    return (it != sortedToOriented.end() && it->first == key) ? &it->second : nullptr;
  }
};

// True when b is an even permutation (same orientation) of a; both hold the same nodes.
bool sameOrientation(const Triangle& a, const Triangle& b) {
  for (int s = 0; s < 3; ++s)
    if (a[0] == b[s] && a[1] == b[(s + 1) % 3]) return true;
  return false;
}

int orientWith(const BoundaryIndex& index, std::vector<Triangle>& triangles, int* flipped = nullptr) {
  int onBoundary = 0;
  for (auto& tri : triangles) {
    const Triangle* outward = index.find(tri);
    if (!outward) continue;
    ++onBoundary;
    if (!sameOrientation(*outward, tri)) {
      std::swap(tri[1], tri[2]);
      if (flipped) ++*flipped;
    }
  }
  return onBoundary;
}
}  // namespace

int orientOutward(const TetMesh& mesh, std::vector<Triangle>& triangles) {
  return orientWith(BoundaryIndex(mesh), triangles);
}

void orientSurfaceRegionsOutward(TetMesh& mesh) {
  bool any = false;
  for (const auto& [name, r] : mesh.regions) any = any || !r.triangles.empty();
  if (!any) return;
  const BoundaryIndex index(mesh);
  for (auto& [name, r] : mesh.regions) orientWith(index, r.triangles, &r.flippedTriangles);
}

Vec3 areaVector(const TetMesh& mesh, const Triangle& tri) {
  const Vec3 a = mesh.points.col(tri[0]), b = mesh.points.col(tri[1]), c = mesh.points.col(tri[2]);
  return 0.5 * (b - a).cross(c - a);
}

double surfaceArea(const TetMesh& mesh, const std::vector<Triangle>& triangles) {
  double sum = 0;
  for (const auto& tri : triangles) sum += areaVector(mesh, tri).norm();
  return sum;
}

double curveLength(const TetMesh& mesh, const std::vector<Edge>& edges) {
  double sum = 0;
  for (const auto& e : edges) sum += (mesh.points.col(e[0]) - mesh.points.col(e[1])).norm();
  return sum;
}

}  // namespace sutura::mesh
