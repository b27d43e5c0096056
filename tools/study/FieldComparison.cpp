#include "tools/study/FieldComparison.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sutura::study {
namespace {

// Barycentric weights of p in tetrahedron t.
Eigen::Vector4d barycentric(const TetMesh& mesh, int t, const Vec3& p) {
  const auto& tet = mesh.tets[t];
  const Vec3 a = mesh.points.col(tet[0]);
  Mat3 m;
  m.col(0) = mesh.points.col(tet[1]) - a;
  m.col(1) = mesh.points.col(tet[2]) - a;
  m.col(2) = mesh.points.col(tet[3]) - a;
  const Vec3 l = m.partialPivLu().solve(p - a);
  return Eigen::Vector4d(1 - l.sum(), l.x(), l.y(), l.z());
}

}  // namespace

FieldDifference compareFields(const TetMesh& coarse, const Vector& coarseField, const TetMesh& fine,
                              const Vector& fineField) {
  FieldDifference d;
  for (int n = 0; n < fine.nodeCount(); ++n)
    d.maxFineMagnitude = std::max(d.maxFineMagnitude, fineField.segment<3>(3 * n).norm());
  double sumSquares = 0;
  for (int n = 0; n < coarse.nodeCount(); ++n) {
    const Vec3 p = coarse.points.col(n);
    int best = -1;
    double bestMin = -std::numeric_limits<double>::infinity();
    Eigen::Vector4d bestWeights;
    for (int t = 0; t < fine.tetCount(); ++t) {
      const Eigen::Vector4d w = barycentric(fine, t, p);
      const double worst = w.minCoeff();
      if (worst > bestMin) {
        bestMin = worst;
        best = t;
        bestWeights = w;
        if (worst >= 0) break;  // inside
      }
    }
    if (best < 0) continue;
    bestWeights = bestWeights.cwiseMax(0.0);
    bestWeights /= bestWeights.sum();
    Vec3 u = Vec3::Zero();
    for (int k = 0; k < 4; ++k) u += bestWeights[k] * fineField.segment<3>(3 * fine.tets[best][k]);
    const double diff = (coarseField.segment<3>(3 * n) - u).norm();
    d.maxDifference = std::max(d.maxDifference, diff);
    sumSquares += diff * diff;
  }
  d.rmsDifference = coarse.nodeCount() ? std::sqrt(sumSquares / coarse.nodeCount()) : 0.0;
  return d;
}

}  // namespace sutura::study
