#include "tools/study/FieldComparison.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sutura::study {

TetLocator::TetLocator(const TetMesh& mesh) : mesh_(mesh) {
  if (mesh.tetCount() == 0 || mesh.nodeCount() == 0) return;
  const Vec3 lo = mesh.points.rowwise().minCoeff(), hi = mesh.points.rowwise().maxCoeff();
  const Vec3 size = (hi - lo).cwiseMax(1e-12);
  // About two tetrahedra per cell on average.
  const double volume = size.prod();
  cell_ = std::cbrt(volume / std::max(1.0, 0.5 * mesh.tetCount()));
  for (int k = 0; k < 3; ++k) cells_[k] = std::clamp(static_cast<int>(std::ceil(size[k] / cell_)), 1, 512);
  origin_ = lo;
  buckets_.assign(static_cast<size_t>(cells_.prod()), {});
  for (int t = 0; t < mesh.tetCount(); ++t) {
    Vec3 a = mesh.points.col(mesh.tets[t][0]), b = a;
    for (int v = 1; v < 4; ++v) {
      a = a.cwiseMin(mesh.points.col(mesh.tets[t][v]));
      b = b.cwiseMax(mesh.points.col(mesh.tets[t][v]));
    }
    const Eigen::Vector3i ca = cellOf(a), cb = cellOf(b);
    for (int i = ca[0]; i <= cb[0]; ++i)
      for (int j = ca[1]; j <= cb[1]; ++j)
        for (int k = ca[2]; k <= cb[2]; ++k)
          buckets_[static_cast<size_t>((k * cells_[1] + j) * cells_[0] + i)].push_back(t);
  }
}

Eigen::Vector3i TetLocator::cellOf(const Vec3& p) const {
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k)
    c[k] = std::clamp(static_cast<int>(std::floor((p[k] - origin_[k]) / cell_)), 0, cells_[k] - 1);
  return c;
}

Eigen::Vector4d TetLocator::barycentric(int t, const Vec3& p) const {
  const auto& tet = mesh_.tets[t];
  const Vec3 a = mesh_.points.col(tet[0]);
  Mat3 m;
  m.col(0) = mesh_.points.col(tet[1]) - a;
  m.col(1) = mesh_.points.col(tet[2]) - a;
  m.col(2) = mesh_.points.col(tet[3]) - a;
  const Vec3 l = m.partialPivLu().solve(p - a);
  return Eigen::Vector4d(1 - l.sum(), l.x(), l.y(), l.z());
}

TetLocator::Hit TetLocator::locate(const Vec3& p, Outside outside) const {
  Hit hit;
  if (buckets_.empty()) return hit;
  const Eigen::Vector3i c = cellOf(p);
  double best = -std::numeric_limits<double>::infinity();
  const int maxRing = std::max({cells_[0], cells_[1], cells_[2]});
  // Rings of cells around the point's cell, until a tetrahedron holds it; when none does,
  // the best of the first ring that has any tetrahedron and the next one.
  int lastRing = maxRing;
  for (int ring = 0; ring <= std::min(lastRing, maxRing); ++ring) {
    for (int i = c[0] - ring; i <= c[0] + ring; ++i)
      for (int j = c[1] - ring; j <= c[1] + ring; ++j)
        for (int k = c[2] - ring; k <= c[2] + ring; ++k) {
          if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != ring) continue;
          if (i < 0 || j < 0 || k < 0 || i >= cells_[0] || j >= cells_[1] || k >= cells_[2]) continue;
          for (int t : buckets_[static_cast<size_t>((k * cells_[1] + j) * cells_[0] + i)]) {
            const Eigen::Vector4d w = barycentric(t, p);
            const double worst = w.minCoeff();
            if (worst > best) {
              best = worst;
              hit.tet = t;
              hit.weights = w;
            }
          }
        }
    if (best >= -1e-12) break;
    if (hit.tet >= 0 && lastRing == maxRing) lastRing = ring + 1;
  }
  hit.inside = best >= -1e-9;
  if (!hit.inside && hit.tet >= 0 && outside == Outside::Clamp) {
    Eigen::Vector4d w = hit.weights.cwiseMax(0.0);
    w /= w.sum();
    Vec3 q = Vec3::Zero();
    for (int v = 0; v < 4; ++v) q += w[v] * mesh_.points.col(mesh_.tets[hit.tet][v]);
    hit.outsideBy = (q - p).norm();
    hit.weights = w;
  }
  return hit;
}

Vector interpolateField(const TetMesh& mesh, const Vector& field, const Eigen::Matrix3Xd& points,
                        Outside outside) {
  const TetLocator locator(mesh);
  Vector out = Vector::Zero(3 * points.cols());
  for (Eigen::Index n = 0; n < points.cols(); ++n) {
    const TetLocator::Hit h = locator.locate(points.col(n), outside);
    if (h.tet < 0) continue;
    Vec3 u = Vec3::Zero();
    for (int v = 0; v < 4; ++v) u += h.weights[v] * field.segment<3>(3 * mesh.tets[h.tet][v]);
    out.segment<3>(3 * n) = u;
  }
  return out;
}

namespace {

// Differences of `values` (3 per point) from field B interpolated at the points.
FieldDifference differences(const Eigen::Matrix3Xd& points, const Vector& values, const TetMesh& b,
                            const Vector& fieldB, Outside outside) {
  FieldDifference d;
  for (int n = 0; n < b.nodeCount(); ++n)
    d.maxFineMagnitude = std::max(d.maxFineMagnitude, fieldB.segment<3>(3 * n).norm());
  const TetLocator locator(b);
  double sumSquares = 0, sumMagnitudes = 0;
  for (Eigen::Index n = 0; n < points.cols(); ++n) {
    const TetLocator::Hit h = locator.locate(points.col(n), outside);
    if (h.tet < 0) continue;
    if (!h.inside) {
      ++d.outsidePoints;
      d.maxOutsideBy = std::max(d.maxOutsideBy, h.outsideBy);
    }
    Vec3 u = Vec3::Zero();
    for (int v = 0; v < 4; ++v) u += h.weights[v] * fieldB.segment<3>(3 * b.tets[h.tet][v]);
    const double diff = (values.segment<3>(3 * n) - u).norm();
    if (diff > d.maxDifference) {
      d.maxDifference = diff;
      d.worstPoint = points.col(n);
    }
    sumSquares += diff * diff;
    sumMagnitudes += u.squaredNorm();
    d.maxMagnitude = std::max(d.maxMagnitude, u.norm());
    ++d.points;
  }
  if (d.points > 0) {
    d.rmsDifference = std::sqrt(sumSquares / d.points);
    d.rmsMagnitude = std::sqrt(sumMagnitudes / d.points);
  }
  return d;
}

}  // namespace

FieldDifference compareFields(const TetMesh& a, const Vector& fieldA, const TetMesh& b, const Vector& fieldB,
                              Outside outside) {
  return differences(a.points, fieldA, b, fieldB, outside);
}

FieldDifference compareFieldsAt(const Eigen::Matrix3Xd& points, const TetMesh& a, const Vector& fieldA,
                                const TetMesh& b, const Vector& fieldB, Outside outside) {
  return differences(points, interpolateField(a, fieldA, points, outside), b, fieldB, outside);
}

}  // namespace sutura::study
