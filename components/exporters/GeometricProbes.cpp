#include "components/exporters/GeometricProbes.h"

#include <algorithm>
#include <cmath>

#include "framework/base/Error.h"
#include "framework/mechanics/mesh/CurveChains.h"

namespace sutura {

std::vector<double> triangleMaxStretches(const TetMesh& rest, const Vector& x,
                                         const std::vector<std::array<int, 3>>& triangles) {
  std::vector<double> stretch;
  stretch.reserve(triangles.size());
  for (const auto& tri : triangles) {
    // Gram matrices of the two edge vectors: G (rest) and g (deformed). C's eigenvalues in
    // the rest plane are the generalised eigenvalues of g v = λ G v.
    const Vec3 E1 = rest.points.col(tri[1]) - rest.points.col(tri[0]);
    const Vec3 E2 = rest.points.col(tri[2]) - rest.points.col(tri[0]);
    const Vec3 e1 = nodeOf(x, tri[1]) - nodeOf(x, tri[0]);
    const Vec3 e2 = nodeOf(x, tri[2]) - nodeOf(x, tri[0]);
    Mat2 G, g;
    G << E1.dot(E1), E1.dot(E2), E1.dot(E2), E2.dot(E2);
    g << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
    const double detG = G.determinant();
    if (!(detG > 1e-30 * G.trace() * G.trace())) {
      stretch.push_back(1.0);
      continue;
    }
    const Mat2 M = G.inverse() * g;  // similar to a symmetric positive semi-definite matrix
    const double tr = M.trace(), det = M.determinant();
    const double disc = std::max(0.0, tr * tr / 4 - det);
    const double largest = tr / 2 + std::sqrt(disc);
    stretch.push_back(std::sqrt(std::max(0.0, largest)));
  }
  return stretch;
}

CurveProbe probeCurve(const TetMesh& rest, const Vector& x, const Region& curve) {
  if (curve.kind != RegionKind::Curve)
    throw MeshError("region '" + curve.name + "' is a " + regionKindName(curve.kind) +
                    " region, not a curve");
  CurveProbe probe;
  probe.nodeCount = static_cast<int>(curve.nodes.size());
  for (const auto& e : curve.edges) {
    probe.restLength += (rest.points.col(e[1]) - rest.points.col(e[0])).norm();
    probe.length += (nodeOf(x, e[1]) - nodeOf(x, e[0])).norm();
  }
  auto chains = mesh::orderIntoChains(curve.edges);
  if (!chains || chains->size() != 1 || chains->front().closed || chains->front().nodes.size() < 2)
    return probe;
  const std::vector<int>& nodes = chains->front().nodes;
  const Vec3 a = nodeOf(x, nodes.front()), b = nodeOf(x, nodes.back());
  probe.chordLength = (b - a).norm();
  double deviation = 0;
  for (int n : nodes) {
    const Vec3 p = nodeOf(x, n) - a;
    // Distance to the line through a and b; to a itself when the ends coincide.
    const double d = probe.chordLength > 0 ? p.cross((b - a) / probe.chordLength).norm() : p.norm();
    deviation = std::max(deviation, d);
  }
  probe.maxChordDeviation = deviation;
  return probe;
}

Vec3 regionCentre(const Vector& x, const Region& region) {
  Vec3 sum = Vec3::Zero();
  for (int n : region.nodes) sum += nodeOf(x, n);
  return region.nodes.empty() ? sum : Vec3(sum / static_cast<double>(region.nodes.size()));
}

double boundingDiagonal(const Vector& x) {
  if (x.size() < 3) return 0;
  const Eigen::Map<const Eigen::Matrix3Xd> p(x.data(), 3, x.size() / 3);
  return (p.rowwise().maxCoeff() - p.rowwise().minCoeff()).norm();
}

}  // namespace sutura
