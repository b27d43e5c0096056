#include "framework/mechanics/mesh/TetLocator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sutura::mesh {

namespace {
// Round-off of barycentric coordinates: a point on a shared face is inside either tetrahedron.
constexpr double kOnFace = 1e-12;
}  // namespace

TetLocator::TetLocator(const TetMesh& mesh, const Eigen::Matrix3Xd& points) : mesh_(mesh) {
  const int n = mesh.tetCount();
  inverseEdges_.resize(n);
  origins_.resize(n);
  std::vector<Eigen::Vector3d> low(n), high(n);
  for (int t = 0; t < n; ++t) {
    const auto& v = mesh.tets[t];
    Eigen::Matrix3d edges;
    for (int a = 0; a < 3; ++a) edges.col(a) = points.col(v[a + 1]) - points.col(v[0]);
    inverseEdges_[t] = edges.inverse();
    origins_[t] = points.col(v[0]);
    low[t] = high[t] = points.col(v[0]);
    for (int a = 1; a < 4; ++a) {
      low[t] = low[t].cwiseMin(points.col(v[a]));
      high[t] = high[t].cwiseMax(points.col(v[a]));
    }
  }
  if (n == 0) return;
  Eigen::Vector3d lo = low[0], hi = high[0];
  for (int t = 1; t < n; ++t) {
    lo = lo.cwiseMin(low[t]);
    hi = hi.cwiseMax(high[t]);
  }
  // About one cell per tetrahedron: a tetrahedron's box then overlaps a few cells.
  const Eigen::Vector3d extent = (hi - lo).cwiseMax(1e-12 * std::max(1.0, (hi - lo).maxCoeff()));
  cell_ = std::cbrt(extent.prod() / n);
  lower_ = lo;
  // A flat or needle-like mesh would get far more cells than tetrahedra along its long sides:
  // the cells grow until there are at most about 4 per tetrahedron.
  auto setDimensions = [&] {
    for (int a = 0; a < 3; ++a)
      dims_[a] = int(std::clamp(std::ceil(extent[a] / cell_), 1.0, double(1 << 20)));
  };
  setDimensions();
  while (double(dims_[0]) * dims_[1] * dims_[2] > 4.0 * n + 64) {
    cell_ *= 1.25;
    setDimensions();
  }
  const int cells = dims_[0] * dims_[1] * dims_[2];
  start_.assign(cells + 1, 0);
  auto forCells = [&](int t, auto&& visit) {
    const auto a = cellOf(low[t]), b = cellOf(high[t]);
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) visit(cellIndex(i, j, k));
  };
  for (int t = 0; t < n; ++t) forCells(t, [&](int c) { ++start_[c + 1]; });
  for (int c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  tets_.resize(start_[cells]);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int t = 0; t < n; ++t) forCells(t, [&](int c) { tets_[fill[c]++] = t; });
}

std::array<int, 3> TetLocator::cellOf(const Eigen::Vector3d& p) const {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) {
    const double s = std::floor((p[a] - lower_[a]) / cell_);
    c[a] = int(std::clamp(s, 0.0, double(dims_[a] - 1)));  // points outside the grid: the nearest cell
  }
  return c;
}

TetLocation TetLocator::weightsIn(int tet, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d w = inverseEdges_[tet] * (p - origins_[tet]);
  TetLocation l;
  l.tet = tet;
  l.weights = {1 - w.sum(), w[0], w[1], w[2]};
  l.outside = -*std::min_element(l.weights.begin(), l.weights.end());
  return l;
}

TetLocation TetLocator::locate(const Eigen::Vector3d& p) const {
  TetLocation best;
  best.outside = std::numeric_limits<double>::infinity();
  if (mesh_.tetCount() == 0) return best;
  const auto centre = cellOf(p);
  const int maxRing = std::max({dims_[0], dims_[1], dims_[2]});
  // Rings of cells around p's cell; a containing tetrahedron ends the search, otherwise the
  // ring after the first one with candidates does (the least-outside one is near).
  int lastRing = maxRing;
  for (int ring = 0; ring <= lastRing; ++ring) {
    for (int k = centre[2] - ring; k <= centre[2] + ring; ++k)
      for (int j = centre[1] - ring; j <= centre[1] + ring; ++j)
        for (int i = centre[0] - ring; i <= centre[0] + ring; ++i) {
          if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) continue;
          const bool onRing =
              std::max({std::abs(i - centre[0]), std::abs(j - centre[1]), std::abs(k - centre[2])}) == ring;
          if (!onRing) continue;
          const int c = cellIndex(i, j, k);
          for (int s = start_[c]; s < start_[c + 1]; ++s) {
            const TetLocation l = weightsIn(tets_[s], p);
            if (l.outside < best.outside) best = l;
          }
        }
    if (best.outside <= kOnFace) return best;
    if (best.tet >= 0 && lastRing == maxRing) lastRing = ring + 1;
  }
  return best;
}

}  // namespace sutura::mesh
