#include "components/breast/WedgeClosingMap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace sutura::breast {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double smootherstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * t * (10 - 15 * t + 6 * t * t);  // flat (zero slope and curvature) at both ends
}

// One rear sector: φ in [from, from + width] (right) or [to - width, to] (left), ρ >= inner.
struct Sector {
  bool present = false;
  double width = 0, inner = 0;
};

}  // namespace

double angleAroundAxis(const Vec3& p) { return std::atan2(-p.x(), -p.z()); }

double minJacobian(const TetMesh& rest, const Vector& x) {
  double worst = std::numeric_limits<double>::infinity();
  for (int t = 0; t < rest.tetCount(); ++t) {
    const auto& v = rest.tets[t];
    Mat3 D;
    for (int k = 0; k < 3; ++k) D.col(k) = x.segment<3>(3 * v[k + 1]) - x.segment<3>(3 * v[0]);
    worst = std::min(worst, D.determinant() / 6.0 / rest.tetVolume(t));
  }
  return worst;
}

double automaticBlendHeight(const TetMesh& rest, WedgeClosing closing, const ClosingNodes& nodes,
                            double minJacobianWanted) {
  double height = 0;
  for (int n = 0; n < rest.nodeCount(); ++n) height = std::max(height, rest.points(1, n));
  if (!(height > 0))
    throw std::invalid_argument("wedge closing: the mesh has no height above the trunk plane y = 0");
  double best = height, bestJacobian = -std::numeric_limits<double>::infinity();
  for (double factor : {1.0, 1.5, 2.0, 3.0, 4.0}) {
    closing.blendHeight = factor * height;
    const double j = minJacobian(rest, closeWedge(rest, closing, nodes));
    if (j >= minJacobianWanted) return closing.blendHeight;
    if (j > bestJacobian) bestJacobian = j, best = closing.blendHeight;
  }
  return best;
}

std::vector<double> closingTurns(const TetMesh& rest, const WedgeClosing& c, const ClosingNodes& nodes) {
  const double aL = c.alphaLeftDeg * kDeg, aR = c.alphaRightDeg * kDeg, th = c.thetaDeg * kDeg;
  const double kept = 2 * kPi - aL - aR;
  if (!(kept > 0)) throw std::invalid_argument("wedge closing: alphaL + alphaR must be below 360 degrees");
  if (!(th >= -aL - 1e-12 && th <= aR + 1e-12))
    throw std::invalid_argument("wedge closing: theta must lie inside the wedge, in [-alphaL, alphaR]");
  if (!(c.blendHeight > 0)) throw std::invalid_argument("wedge closing: blendHeight must be > 0");

  const int N = rest.nodeCount();
  double scale = 0;
  for (int n = 0; n < N; ++n) scale = std::max(scale, rest.points.col(n).norm());
  const double axisTolerance = 1e-9 * std::max(scale, 1e-3);

  // φ in the kept range [αR, 2π - αL] (a node exactly on a face gets the face's value).
  std::vector<char> role(N, 0);  // 1: cut right, 2: cut left
  for (int n : nodes.cutRight) role[n] = 1;
  for (int n : nodes.cutLeft) role[n] = 2;
  auto keptAngle = [&](int n) {
    if (role[n] == 1) return aR;
    if (role[n] == 2) return 2 * kPi - aL;
    double phi = angleAroundAxis(rest.points.col(n));
    if (phi < aR - 1e-9) phi += 2 * kPi;
    return std::clamp(phi, aR, 2 * kPi - aL);
  };
  auto radius = [&](int n) { return std::hypot(rest.points(0, n), rest.points(2, n)); };

  // Rear sectors measured from their nodes.
  auto sector = [&](const std::vector<int>& list, bool right) {
    Sector s;
    s.inner = std::numeric_limits<double>::infinity();
    for (int n : list) {
      const double r = radius(n);
      if (r <= axisTolerance) {
        s.inner = 0;
        continue;
      }
      s.present = true;
      s.width = std::max(s.width, right ? keptAngle(n) - aR : 2 * kPi - aL - keptAngle(n));
      s.inner = std::min(s.inner, r);
    }
    s.present = s.present && s.width > 1e-9;
    return s;
  };
  const Sector rearR = sector(nodes.slidingRight, true), rearL = sector(nodes.slidingLeft, false);
  auto rearWeight = [&](double phi, double r) {
    double w = 0;
    if (rearR.present && r >= rearR.inner * (1 - 1e-9) && phi <= aR + rearR.width)
      w = std::max(w, smootherstep(1 - (phi - aR) / rearR.width));
    if (rearL.present && r >= rearL.inner * (1 - 1e-9) && phi >= 2 * kPi - aL - rearL.width)
      w = std::max(w, smootherstep(1 - (2 * kPi - aL - phi) / rearL.width));
    return w;
  };

  std::vector<double> turn(N, 0.0);
  for (int n = 0; n < N; ++n) {
    const double r = radius(n);
    if (r <= axisTolerance) continue;  // on the axis: a rotation leaves it in place
    const double phi = keptAngle(n);
    const double delta = th + (phi - aR) * 2 * kPi / kept - phi;
    double b = 1;
    if (role[n] == 0) {
      const double s = smootherstep(rest.points(1, n) / c.blendHeight);
      b = s + (1 - s) * rearWeight(phi, r);
    }
    // A node exactly on a face turns from the face's angle (its φ may differ by round-off).
    // Wrapped to (-π, π]: the kept range runs past π, atan2 does not.
    turn[n] = std::remainder(phi + b * delta - angleAroundAxis(rest.points.col(n)), 2 * kPi);
  }
  return turn;
}

Vector turnAroundAxis(const Vector& x, const std::vector<double>& turn, double fraction) {
  Vector out = x;
  for (std::size_t n = 0; n < turn.size(); ++n) {
    if (turn[n] == 0) continue;
    const double a = fraction * turn[n], c = std::cos(a), s = std::sin(a);
    // x = -r sin φ, z = -r cos φ: turning φ by a gives x' = x c + z s, z' = z c - x s.
    const double px = x[3 * n + 0], pz = x[3 * n + 2];
    out[3 * n + 0] = px * c + pz * s;
    out[3 * n + 2] = pz * c - px * s;
  }
  return out;
}

Vector closeWedge(const TetMesh& rest, const WedgeClosing& c, const ClosingNodes& nodes) {
  return turnAroundAxis(rest.positions(), closingTurns(rest, c, nodes), 1.0);
}

}  // namespace sutura::breast
