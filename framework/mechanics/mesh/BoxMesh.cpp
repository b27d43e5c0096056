#include "framework/mechanics/mesh/BoxMesh.h"

#include <cmath>
#include <string>

#include "framework/base/Error.h"
#include "framework/base/MemoryBudget.h"
#include "framework/mechanics/mesh/SurfaceExtraction.h"

namespace sutura::mesh {

TetMesh makeBoxMesh(const Vec3& origin, const Vec3& size, const std::array<int, 3>& divisions) {
  if (!origin.allFinite()) throw InputError("box origin must be finite");
  for (int k = 0; k < 3; ++k) {
    if (!(size[k] > 0) || !std::isfinite(size[k]))
      throw InputError("box size must be positive and finite in x, y and z");
    if (divisions[k] < 1) throw InputError("box divisions must be at least 1 along each axis");
  }
  const long long nx = divisions[0], ny = divisions[1], nz = divisions[2];
  // The sizes in double first: the products of three ints overflow long long.
  const double nodesEstimate = double(nx + 1) * double(ny + 1) * double(nz + 1),
               tetsEstimate = 6.0 * double(nx) * double(ny) * double(nz);
  const std::string cells = std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz);
  // 3 coordinates per node index into Vector of int-indexed sparse matrices later.
  if (nodesEstimate > double(1LL << 29) || tetsEstimate > double(1LL << 30))
    throw InputError("box with " + cells + " cells is too large");
  checkMemoryEstimate(tetMeshRunBytes(nodesEstimate, tetsEstimate), "a box of " + cells + " cells");
  const long long nodes = (nx + 1) * (ny + 1) * (nz + 1), tets = 6 * nx * ny * nz;
  auto id = [&](long long i, long long j, long long k) {
    return static_cast<int>(i + (nx + 1) * (j + (ny + 1) * k));
  };

  TetMesh mesh;
  mesh.points.resize(3, nodes);
  for (long long k = 0; k <= nz; ++k)
    for (long long j = 0; j <= ny; ++j)
      for (long long i = 0; i <= nx; ++i)
        // i / n * L exactly at the ends: the faces are exactly at origin and origin + size.
        mesh.points.col(id(i, j, k)) =
            origin + Vec3(size.x() * static_cast<double>(i) / nx, size.y() * static_cast<double>(j) / ny,
                          size.z() * static_cast<double>(k) / nz);

  // Kuhn split: walk from corner (0,0,0) to (1,1,1) of the cell, one axis at a time in the
  // order of each permutation. Odd permutations give negative orientation: swap two nodes.
  static constexpr int kPerm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  mesh.tets.reserve(tets);
  for (long long k = 0; k < nz; ++k)
    for (long long j = 0; j < ny; ++j)
      for (long long i = 0; i < nx; ++i)
        for (int p = 0; p < 6; ++p) {
          long long c[3] = {i, j, k};
          std::array<int, 4> tet;
          tet[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[kPerm[p][s]];
            tet[s + 1] = id(c[0], c[1], c[2]);
          }
          if (p >= 3) std::swap(tet[1], tet[2]);
          mesh.tets.push_back(tet);
        }

  Region all;
  all.name = "all";
  all.kind = RegionKind::Volume;
  all.tets.resize(mesh.tets.size());
  for (size_t t = 0; t < all.tets.size(); ++t) all.tets[t] = static_cast<int>(t);
  mesh.addRegion(std::move(all));

  // Grid index of a node, to classify boundary triangles by face.
  auto gridOf = [&](int n, int axis) {
    const long long q = n;
    if (axis == 0) return q % (nx + 1);
    if (axis == 1) return (q / (nx + 1)) % (ny + 1);
    return q / ((nx + 1) * (ny + 1));
  };
  const long long last[3] = {nx, ny, nz};
  static const char* kAxis[3] = {"x", "y", "z"};
  Region boundary;
  boundary.name = "boundary";
  boundary.kind = RegionKind::Surface;
  boundary.triangles = boundaryOfMesh(mesh);
  Region faces[3][2];
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      faces[a][s].name = std::string(kAxis[a]) + (s ? "max" : "min");
      faces[a][s].kind = RegionKind::Surface;
    }
  for (const auto& tri : boundary.triangles)
    for (int a = 0; a < 3; ++a)
      for (int s = 0; s < 2; ++s) {
        const long long target = s ? last[a] : 0;
        if (gridOf(tri[0], a) == target && gridOf(tri[1], a) == target && gridOf(tri[2], a) == target)
          faces[a][s].triangles.push_back(tri);
      }
  mesh.addRegion(std::move(boundary));
  for (auto& axisFaces : faces)
    for (auto& f : axisFaces) mesh.addRegion(std::move(f));

  // Edges: fix two axes at an end each, run along the third.
  for (int run = 0; run < 3; ++run) {
    const int a = run == 0 ? 1 : 0, b = run == 2 ? 1 : 2;  // the two fixed axes, a < b
    for (int sa = 0; sa < 2; ++sa)
      for (int sb = 0; sb < 2; ++sb) {
        Region curve;
        curve.name = std::string(kAxis[a]) + (sa ? "max" : "min") + "_" + kAxis[b] + (sb ? "max" : "min");
        curve.kind = RegionKind::Curve;
        long long c[3];
        c[a] = sa ? last[a] : 0;
        c[b] = sb ? last[b] : 0;
        for (long long t = 0; t < last[run]; ++t) {
          c[run] = t;
          const int from = id(c[0], c[1], c[2]);
          c[run] = t + 1;
          curve.edges.push_back({from, id(c[0], c[1], c[2])});
        }
        mesh.addRegion(std::move(curve));
      }
  }
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        Region corner;
        corner.name = std::string("x") + (sx ? "max" : "min") + "_y" + (sy ? "max" : "min") + "_z" +
                      (sz ? "max" : "min");
        corner.kind = RegionKind::Points;
        corner.nodes = {id(sx ? nx : 0, sy ? ny : 0, sz ? nz : 0)};
        mesh.addRegion(std::move(corner));
      }
  return mesh;
}

}  // namespace sutura::mesh
