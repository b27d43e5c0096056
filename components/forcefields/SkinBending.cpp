#include "components/forcefields/SkinBending.h"

#include <cassert>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "components/forcefields/HessianJet.h"

namespace sutura {

namespace {
using Jet = HessianJet<12>;
using JetVec = std::array<Jet, 3>;
JetVec minus(const JetVec& a, const JetVec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
JetVec cross(const JetVec& a, const JetVec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Jet dot(const JetVec& a, const JetVec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// θ − θ̄ in (−π, π]: a hinge that crosses ±π is still a small change.
double wrapped(double d) {
  if (d > std::numbers::pi) return d - 2 * std::numbers::pi;
  if (d <= -std::numbers::pi) return d + 2 * std::numbers::pi;
  return d;
}
}  // namespace

double plateBendingStiffness(double youngModulus, double thickness, double poissonRatio) {
  return youngModulus * thickness * thickness * thickness / (12 * (1 - poissonRatio * poissonRatio));
}

// θ = atan2((n_A × n_B)·e, (n_A·n_B) |e|) with n_A = e × (x2 − x0), n_B = (x3 − x1) × e:
// both normals of length 2 × area, so no division is needed.
double hingeAngle(const Vec3& x0, const Vec3& x1, const Vec3& x2, const Vec3& x3) {
  const Vec3 e = x1 - x0, nA = e.cross(x2 - x0), nB = (x3 - x1).cross(e);
  return std::atan2(nA.cross(nB).dot(e), nA.dot(nB) * e.norm());
}

std::vector<HingeTopology> surfaceHinges(const std::vector<std::array<int, 3>>& triangles) {
  // Each directed edge once: a second triangle traversing it the same way is an orientation
  // flip, or a third triangle on the edge.
  std::map<std::pair<int, int>, int> byDirectedEdge;
  for (int t = 0; t < int(triangles.size()); ++t)
    for (int s = 0; s < 3; ++s) {
      const std::pair<int, int> edge{triangles[t][s], triangles[t][(s + 1) % 3]};
      if (const auto [it, added] = byDirectedEdge.emplace(edge, t); !added)
        throw std::invalid_argument(
            "triangles " + std::to_string(it->second) + " and " + std::to_string(t) +
            " traverse the edge between nodes " + std::to_string(edge.first) + " and " +
            std::to_string(edge.second) +
            " the same way: the surface is not consistently oriented, or more than two triangles share the edge");
    }
  auto opposite = [&](int t, const std::pair<int, int>& edge) {
    for (int n : triangles[t])
      if (n != edge.first && n != edge.second) return n;
    return -1;
  };
  std::vector<HingeTopology> hinges;
  for (const auto& [edge, t] : byDirectedEdge) {
    if (edge.first > edge.second) continue;  // each undirected edge once
    const auto other = byDirectedEdge.find({edge.second, edge.first});
    if (other == byDirectedEdge.end()) continue;
    hinges.push_back(
        {{edge.first, edge.second, opposite(t, edge), opposite(other->second, edge)}, {t, other->second}});
  }
  return hinges;
}

std::vector<SkinHinge> restHinges(const std::vector<HingeTopology>& hinges,
                                  const std::vector<std::array<int, 3>>& triangles,
                                  const Eigen::Matrix3Xd& rest, double bendingStiffness) {
  auto point = [&](int n) { return Vec3(rest.col(n)); };
  auto area = [&](int t) {
    const auto& tri = triangles[t];
    return 0.5 * (point(tri[1]) - point(tri[0])).cross(point(tri[2]) - point(tri[0])).norm();
  };
  std::vector<SkinHinge> result;
  result.reserve(hinges.size());
  for (const HingeTopology& h : hinges) {
    const auto& n = h.nodes;
    const double edgeLength2 = (point(n[1]) - point(n[0])).squaredNorm();
    result.push_back({n, 1.5 * bendingStiffness * edgeLength2 / (area(h.triangles[0]) + area(h.triangles[1])),
                      hingeAngle(point(n[0]), point(n[1]), point(n[2]), point(n[3]))});
  }
  return result;
}

SkinBendingTerm::SkinBendingTerm(std::vector<SkinHinge> hinges) : hinges_(std::move(hinges)) {
  for ([[maybe_unused]] const SkinHinge& h : hinges_) assert(h.stiffness >= 0 && std::isfinite(h.stiffness));
}

bool SkinBendingTerm::evaluateElement(int e, const double* xe, double& value, double* grad,
                                      double* hess) const {
  const SkinHinge& hinge = hinges_[e];
  if (!grad && !hess) {  // the line search's many evaluations: plain doubles
    const Vec3 x0(xe[0], xe[1], xe[2]), x1(xe[3], xe[4], xe[5]), x2(xe[6], xe[7], xe[8]),
        x3(xe[9], xe[10], xe[11]);
    const Vec3 edge = x1 - x0;
    if (!(edge.cross(x2 - x0).squaredNorm() > 0 && (x3 - x1).cross(edge).squaredNorm() > 0)) return false;
    const double d = wrapped(hingeAngle(x0, x1, x2, x3) - hinge.restAngle);
    value = hinge.stiffness * d * d;
    return std::isfinite(value);
  }
  std::array<JetVec, 4> x;
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 3; ++c) x[a][c] = Jet::variable(xe[3 * a + c], 3 * a + c);
  const JetVec edge = minus(x[1], x[0]);
  const JetVec nA = cross(edge, minus(x[2], x[0]));
  const JetVec nB = cross(minus(x[3], x[1]), edge);
  if (!(dot(nA, nA).value > 0 && dot(nB, nB).value > 0)) return false;  // a collapsed triangle
  const Jet theta = jetAtan2(dot(cross(nA, nB), edge), dot(nA, nB) * jetSqrt(dot(edge, edge)));
  const double d = wrapped(theta.value - hinge.restAngle), k = hinge.stiffness;
  value = k * d * d;
  if (grad)
    for (int i = 0; i < 12; ++i) grad[i] = 2 * k * d * theta.gradient[i];
  if (hess)
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j)
        hess[i + 12 * j] = 2 * k * (theta.gradient[i] * theta.gradient[j] + d * theta.h(i, j));
  return std::isfinite(value);
}

}  // namespace sutura
