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

// The closing's angles in radians: αL, αR, θ and the kept angle Θ = 2π - αL - αR.
struct ClosingAngles {
  double aL = 0, aR = 0, th = 0, kept = 0;
};

// Throws std::invalid_argument for angles or a blend height that make no closing.
ClosingAngles checkedAngles(const WedgeClosing& c) {
  ClosingAngles a;
  a.aL = c.alphaLeftDeg * kDeg;
  a.aR = c.alphaRightDeg * kDeg;
  a.th = c.thetaDeg * kDeg;
  a.kept = 2 * kPi - a.aL - a.aR;
  if (!(a.kept > 0)) throw std::invalid_argument("wedge closing: alphaL + alphaR must be below 360 degrees");
  if (!(a.th >= -a.aL - 1e-12 && a.th <= a.aR + 1e-12))
    throw std::invalid_argument("wedge closing: theta must lie inside the wedge, in [-alphaL, alphaR]");
  if (!(c.blendHeight > 0)) throw std::invalid_argument("wedge closing: blendHeight must be > 0");
  return a;
}

// Where the nodes of the rest mesh lie around the y axis: their distance ρ from it,
// their angle φ in the kept range and whether they are on a cut face.
class WedgeFrame {
 public:
  WedgeFrame(const TetMesh& rest, const ClosingAngles& angles, const ClosingNodes& nodes)
      : rest_(rest), a_(angles), role_(rest.nodeCount(), 0) {
    double scale = 0;
    for (int n = 0; n < rest.nodeCount(); ++n) scale = std::max(scale, rest.points.col(n).norm());
    axisTolerance_ = 1e-9 * std::max(scale, 1e-3);
    for (int n : nodes.cutRight) role_[n] = 1;
    for (int n : nodes.cutLeft) role_[n] = 2;
  }

  double radius(int n) const { return std::hypot(rest_.points(0, n), rest_.points(2, n)); }
  // On the axis: a rotation leaves the node in place.
  bool onAxis(double radius) const { return radius <= axisTolerance_; }
  bool onCutFace(int n) const { return role_[n] != 0; }
  // φ in the kept range [αR, 2π - αL] (a node exactly on a face gets the face's value).
  double keptAngle(int n) const {
    if (role_[n] == 1) return a_.aR;
    if (role_[n] == 2) return 2 * kPi - a_.aL;
    double phi = angleAroundAxis(rest_.points.col(n));
    if (phi < a_.aR - 1e-9) phi += 2 * kPi;
    return std::clamp(phi, a_.aR, 2 * kPi - a_.aL);
  }
  // A rear sector measured from its nodes (the right one from αR up, the left one from
  // 2π - αL down).
  Sector sector(const std::vector<int>& list, bool right) const {
    Sector s;
    s.inner = std::numeric_limits<double>::infinity();
    for (int n : list) {
      const double r = radius(n);
      if (onAxis(r)) {
        s.inner = 0;
        continue;
      }
      s.present = true;
      s.width = std::max(s.width, right ? keptAngle(n) - a_.aR : 2 * kPi - a_.aL - keptAngle(n));
      s.inner = std::min(s.inner, r);
    }
    s.present = s.present && s.width > 1e-9;
    return s;
  }

 private:
  const TetMesh& rest_;
  ClosingAngles a_;
  std::vector<char> role_;  // 1: cut right, 2: cut left
  double axisTolerance_ = 0;
};

// The weight w(φ, ρ) of the rear sectors: 1 on their cut-face edge, 0 beyond them.
double rearWeight(const ClosingAngles& a, const Sector& rearR, const Sector& rearL, double phi, double r) {
  double w = 0;
  if (rearR.present && r >= rearR.inner * (1 - 1e-9) && phi <= a.aR + rearR.width)
    w = std::max(w, smootherstep(1 - (phi - a.aR) / rearR.width));
  if (rearL.present && r >= rearL.inner * (1 - 1e-9) && phi >= 2 * kPi - a.aL - rearL.width)
    w = std::max(w, smootherstep(1 - (2 * kPi - a.aL - phi) / rearL.width));
  return w;
}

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
  const ClosingAngles a = checkedAngles(c);
  const WedgeFrame frame(rest, a, nodes);
  const Sector rearR = frame.sector(nodes.slidingRight, true), rearL = frame.sector(nodes.slidingLeft, false);

  std::vector<double> turn(rest.nodeCount(), 0.0);
  for (int n = 0; n < rest.nodeCount(); ++n) {
    const double r = frame.radius(n);
    if (frame.onAxis(r)) continue;  // on the axis: a rotation leaves it in place
    const double phi = frame.keptAngle(n);
    const double delta = a.th + (phi - a.aR) * 2 * kPi / a.kept - phi;
    double b = 1;
    if (!frame.onCutFace(n)) {
      const double s = smootherstep(rest.points(1, n) / c.blendHeight);
      b = s + (1 - s) * rearWeight(a, rearR, rearL, phi, r);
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
