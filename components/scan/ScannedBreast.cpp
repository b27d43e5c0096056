#include "components/scan/ScannedBreast.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "components/scan/ScanSurfaceExporter.h"
#include "components/scan/SurfaceReader.h"
#include "components/scan/SurfaceTopology.h"
#include "framework/base/Progress.h"

namespace sutura {
namespace {

constexpr double kPi = std::numbers::pi;

// A ray that refuses the scan (not star-shaped, a hole): the message says where.
class ScanRayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string vec(const Vec3& v, double factor = 1, int digits = 4) {
  char b[120];
  std::snprintf(b, sizeof b, "(%.*f, %.*f, %.*f)", digits, v.x() * factor, digits, v.y() * factor, digits,
                v.z() * factor);
  return b;
}

// Unit direction at elevation ψ above the trunk plane and azimuth φ (docs/notation.md §1:
// d(φ) = (-sin φ, 0, -cos φ)).
Vec3 direction(double psi, double phi) {
  return Vec3(-std::cos(psi) * std::sin(phi), std::sin(psi), -std::cos(psi) * std::cos(phi));
}

double degrees(double rad) { return rad * 180 / kPi; }

// The longest boundary loop of the scan: its rim, where it was cut off at the chest.
const scan::BoundaryLoop* rimLoop(const std::vector<scan::BoundaryLoop>& loops) {
  const scan::BoundaryLoop* rim = nullptr;
  for (const auto& loop : loops)
    if (!rim || loop.length > rim->length) rim = &loop;
  return rim;
}

}  // namespace

ScannedBreast::ScannedBreast() = default;
ScannedBreast::~ScannedBreast() = default;

std::string ScannedBreast::scanPoint(const Vec3& model) const { return vec(frame_.toScan(model), 1, 3); }

void ScannedBreast::checkUnits(const std::vector<Vec3>& model) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  int front = 0;
  for (const Vec3& p : model)
    if (p.y() > 0) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      ++front;
    }
  if (front < 4)
    fail(
        chestNormal,
        "no part of the scan lies in front of the chest plane (y > 0 along chestNormal): chestNormal must point "
        "out of the chest and chestPoint lie on the chest wall");
  const double size = (hi - lo).norm();
  if (size < 0.03 || size > 0.6) {
    // The power of ten that brings the size nearest to 20 cm.
    const double k = std::round(std::log10(0.2 / size));
    char line[300];
    std::snprintf(
        line, sizeof line,
        "the scan in front of the chest is %.3g m across with scale=\"%g\", not a breast's 3-60 cm: "
        "probably scale=\"%g\" was meant (the scan's unit to metres: 0.001 for mm, 0.01 for cm)",
        size, scale(), scale() * std::pow(10.0, k));
    fail(scale, line);
  }
}

// A sphere with its centre on the axis, |p - (0, -d, 0)|² = R², is linear in (d, R² - d²):
// |p|² = -2 d y + (R² - d²). Least squares over the vertices in front of the chest.
void ScannedBreast::fitCentre(const std::vector<Vec3>& model) {
  double sy = 0, syy = 0, sq = 0, syq = 0;
  int n = 0;
  for (const Vec3& p : model)
    if (p.y() > 0) {
      const double q = p.squaredNorm();
      sy += p.y(), syy += p.y() * p.y(), sq += q, syq += p.y() * q, ++n;
    }
  const double my = sy / n, mq = sq / n, var = syy / n - my * my;
  double d = var > 0 ? -0.5 * (syq / n - my * mq) / var : 0.0;
  if (centreDepth() >= 0) d = centreDepth();
  double c = mq + 2 * d * my;  // R² - d² for this d
  const double r2 = c + d * d;
  double R = r2 > 0 ? std::sqrt(r2) : 0.0;
  if (!(R > 0)) fail(file, "the scan's points do not fit a sphere about the axis (is the nipple marked?)");
  if (centreDepth() < 0) d = std::clamp(d, 0.0, 0.5 * R);  // automatic: keep the centre well inside
  if (!(d < 0.9 * R))
    fail(centreDepth, "must be less than 0.9 of the breast's fitted radius " + std::to_string(R) + " m");
  depth_ = d;
  nominalRadius_ = R;
}

double ScannedBreast::skinRadius(const Vec3& u) const {
  const Vec3 centre(0, -depth_, 0);
  const auto hits = rays_->hits(centre, u, mergeDistance_);
  std::vector<double> front;
  for (const auto& h : hits)
    if (centre.y() + h.t * u.y() >= 0) front.push_back(h.t);
  if (front.size() > 1)
    throw ScanRayError(
        "the scan is not star-shaped about the centre (0, " + std::to_string(-depth_) +
        ", 0) m of the model frame: the ray in the direction " + vec(u) + " (model frame; " +
        vec(frame_.directionToScan(u)) + " in the scan's) crosses the skin " + std::to_string(front.size()) +
        " times in front of the chest, at " + scanPoint(centre + front[0] * u) + " and " +
        scanPoint(centre + front[1] * u) +
        " (scan coordinates); give a centreDepth from which every point of the skin is seen once, "
        "or repair the scan there");
  if (front.size() == 1) return front[0];
  // Nothing in front of the chest: the skin along this ray is behind the plane (where the
  // bisection for the rim looks), or missing.
  return hits.empty() ? 0.0 : hits.front().t;
}

std::vector<SkinPointField> ScannedBreast::skinPointFields(const Vector& x) const {
  std::call_once(distanceBuilt_, [this] {
    distance_ = std::make_unique<scan::SurfaceDistance>(rays_->vertices(), rays_->triangles());
    // Which side the scan's triangles face: the axis ray from the centre leaves through the skin.
    const auto hits = rays_->hits(Vec3(0, -depth_, 0), Vec3(0, 1, 0), mergeDistance_);
    outward_ = !hits.empty() && hits.back().cosine < 0 ? -1.0 : 1.0;
  });
  // On the skin's nodes only: deep inside, a point's nearest-point query visits many more of
  // the tree's boxes (the scan is concave seen from there), and nothing reads those values.
  SkinPointField f{"signedDistanceToScan", "m", std::vector<double>(x.size() / 3, 0.0)};
  std::vector<char> done(f.values.size(), 0);
  for (const auto& t : mesh_.region("skin").triangles)
    for (int v : t)
      if (!done[v]) {
        done[v] = 1;
        f.values[v] = outward_ * distance_->nearest(nodeOf(x, v)).signedDistance;
      }
  return {std::move(f)};
}

// The elevation at which the rays of meridian φ meet the skin on the chest plane.
double ScannedBreast::rimElevation(double phi) const {
  if (depth_ <= 0) return 0;
  double lo = 0, hi = kPi / 2;
  for (int it = 0; it < 40; ++it) {  // to 1e-12 rad; the generator fades out what is left
    const double mid = 0.5 * (lo + hi);
    (skinRadius(direction(mid, phi)) * std::sin(mid) < depth_ ? lo : hi) = mid;
  }
  return hi;  // the side whose ray meets the skin in front of the chest
}

double ScannedBreast::rimTolerance() const { return std::max(0.002, 0.02 * nominalRadius_); }

// The base's radius (distance of the rim from the axis) at azimuth phi, linear between the
// meridians checkRays() looked at.
double ScannedBreast::rimRadius(double phi) const {
  const int n = static_cast<int>(rimRadii_.size());
  if (n == 0) return 0;
  double k = phi / (2 * kPi) * n - 0.5;
  k -= n * std::floor(k / n);
  const int m = static_cast<int>(std::floor(k)) % n;
  const double w = k - std::floor(k);
  return (1 - w) * rimRadii_[m] + w * rimRadii_[(m + 1) % n];
}

// Holes found in the triangles: a boundary loop other than the rim (the longest loop) whose
// every point lies more than rimTolerance() in front of the chest plane. However small (the
// rays of checkRays() sample the skin every 0.7-1.4 deg, 1-2 mm on a breast), it is named by
// its centre and size.
void ScannedBreast::checkHoles(const std::vector<scan::BoundaryLoop>& loops) const {
  const scan::BoundaryLoop* rim = rimLoop(loops);
  const std::vector<Vec3>& model = rays_->vertices();
  int holes = 0;
  double largest = -1, lowest = 0;
  Vec3 at = Vec3::Zero();
  std::size_t edges = 0;
  for (const auto& loop : loops) {
    if (&loop == rim || loop.vertices.empty()) continue;
    double low = INFINITY;
    Vec3 centre = Vec3::Zero();
    for (int v : loop.vertices) {
      low = std::min(low, model[v].y());
      centre += model[v];
    }
    if (!(low > rimTolerance())) continue;  // at the rim: its ragged edge, not a hole
    ++holes;
    double size = 0;
    for (int a : loop.vertices)
      for (int b : loop.vertices) size = std::max(size, (model[a] - model[b]).norm());
    if (size > largest) {
      largest = size;
      at = centre / static_cast<double>(loop.vertices.size());
      lowest = low;
      edges = loop.vertices.size();
    }
  }
  if (holes == 0) return;
  char line[1500];
  std::snprintf(
      line, sizeof line,
      "the scan has %d hole%s in the skin (boundary loops of its triangles other than the rim, clear of "
      "the chest plane; or the edges of separate pieces)%s: %.1f mm across, %zu edges round, its centre "
      "at %s (scan coordinates), %.1f mm or more in front of the chest plane; fill the holes in the "
      "scanner's software (hole filling), or crop separate pieces off",
      holes, holes > 1 ? "s" : "", holes > 1 ? ", the largest" : "", largest * 1000, edges,
      scanPoint(at).c_str(), lowest * 1000);
  fail(file, line);
}

// The chest plane must not cut through the breast: no scan point more than rimTolerance()
// behind it whose foot on the plane lies inside the breast's base by more than that (the
// base: the rims of checkRays()). The rim's ragged edge below the plane lies outside the base.
void ScannedBreast::checkChestCrossing() const {
  const double tolerance = rimTolerance();
  double deepest = 0, inside = 0, base = 0, phiAt = 0;
  Vec3 at = Vec3::Zero();
  for (const Vec3& p : rays_->vertices()) {
    if (!(-p.y() > tolerance) || !(-p.y() > deepest)) continue;
    double phi = std::atan2(-p.x(), -p.z());  // direction(psi, phi) = (-cos psi sin phi, ., -cos psi cos phi)
    if (phi < 0) phi += 2 * kPi;
    const double rim = rimRadius(phi), rho = std::hypot(p.x(), p.z());
    if (rho < rim - tolerance) {
      deepest = -p.y();
      inside = rim - rho;
      base = rim;
      phiAt = phi;
      at = p;
    }
  }
  if (!(deepest > 0)) return;
  char line[1500];
  std::snprintf(
      line, sizeof line,
      "scan %s: the scan crosses the chest plane inside the breast: its point %s (scan coordinates) lies %.1f mm behind the "
      "plane and %.1f mm inside the breast's base (the rim there, at phi = %.0f deg, is %.1f mm from the axis); "
      "the skin of the breast must lie in front of the chest plane (up to %.1f mm behind it is tolerated): place "
      "the plane deeper or turn it so that it runs along the chest wall, or crop the scan",
      file().resolved().c_str(), scanPoint(at).c_str(), deepest * 1000, inside * 1000, degrees(phiAt),
      base * 1000, tolerance * 1000);
  if (chestPoints.isSet()) fail(chestPoints, line);
  if (chestPoint.isSet()) fail(chestPoint, line);
  fail(file, line);
}

// Before meshing: along 180 meridians, the rim must lie on the chest plane and every ray
// above it must cross the skin once (no hole, star-shaped).
void ScannedBreast::checkRays() {
  const Vec3 centre(0, -depth_, 0);
  const double rimTolerance = this->rimTolerance();
  constexpr int kMeridians = 180;
  auto meridian = [](int m) { return 2 * kPi * (m + 0.5) / kMeridians; };
  // The rim of every meridian first: the breast's base, for the chest-crossing check.
  std::vector<double> psiRim(kMeridians);
  rimRadii_.assign(kMeridians, 0.0);
  for (int m = 0; m < kMeridians; ++m) {
    psiRim[m] = rimElevation(meridian(m));
    const double r = skinRadius(direction(psiRim[m], meridian(m)));
    rimRadii_[m] = r > 0 ? r * std::cos(psiRim[m]) : 0.0;
  }
  checkChestCrossing();
  double gap = 0, gapPhi = 0;
  Vec3 gapAt = Vec3::Zero();
  for (int m = 0; m < kMeridians; ++m) {
    const double phi = meridian(m);
    // From the apex down: once a ray misses the skin in front of the chest, every lower one
    // must too (else the skin has a hole, or the rim bisection below would be misled).
    const Vec3 centreRay(0, -depth_, 0);
    double firstMiss = -1;
    for (int k = 0; k <= 64; ++k) {
      const double psi = kPi / 2 * (1 - k / 64.0);
      const Vec3 v = direction(psi, phi);
      const double s = skinRadius(v);
      const bool front = s > 0 && centreRay.y() + s * v.y() >= 0;
      if (!front && firstMiss < 0) firstMiss = psi;
      if (front && firstMiss >= 0) {
        const Vec3 w = direction(firstMiss, phi);
        throw ScanRayError(
            "the scan has a hole: the ray from the centre (0, " + std::to_string(-depth_) +
            ", 0) m in the direction " + vec(w) + " (model frame; " + vec(frame_.directionToScan(w)) +
            " in the scan's) meets no skin in front of the chest, though lower rays do; the skin "
            "would be near " +
            scanPoint(centreRay + nominalRadius_ * w) + " (scan coordinates)");
      }
    }
    const double psiB = psiRim[m];
    const Vec3 u = direction(psiB, phi);
    const double r = skinRadius(u);
    const Vec3 rim = centre + r * u;
    if (!(r > 0) || rim.y() > rimTolerance)
      throw ScanRayError(
          "the scan does not reach the chest plane: along the meridian phi = " +
          std::to_string(degrees(phi)) + " deg (direction " + vec(frame_.directionToScan(direction(0, phi))) +
          " in the scan's frame) its lowest point in front of the chest is " +
          std::to_string(std::max(rim.y(), 0.0) * 1000) + " mm above the plane, at " + scanPoint(rim) +
          " (scan coordinates); the scan must run down to (or past) the chest wall all round the breast, or "
          "chestPoint lie lower");
    if (rim.y() > gap) {
      gap = rim.y();
      gapPhi = phi;
      gapAt = rim;
    }
    for (int k = 1; k <= 24; ++k) {
      const double psi = psiB + (kPi / 2 - psiB) * k / 24.0;
      const Vec3 v = direction(psi, phi);
      const double s = skinRadius(v);
      if (!(s > 0) || centre.y() + s * v.y() < 0)
        throw ScanRayError("the scan has a hole: the ray from the centre (0, " + std::to_string(-depth_) +
                           ", 0) m in the direction " + vec(v) + " (model frame; " +
                           vec(frame_.directionToScan(v)) +
                           " in the scan's) meets no skin in front of the chest; it would near " +
                           scanPoint(centre + nominalRadius_ * v) + " (scan coordinates)");
    }
  }
  char line[500];
  if (gap > 1e-5)
    std::snprintf(
        line, sizeof line,
        "the scan's rim ends above the chest plane by up to %.2f mm (at phi = %.0f deg, %s in the scan's "
        "coordinates); the model's rim is pulled onto the plane there, the skin above following by a "
        "share that fades out towards the apex (accepted up to %.1f mm)",
        gap * 1000, degrees(gapPhi), scanPoint(gapAt).c_str(), rimTolerance * 1000);
  else
    std::snprintf(line, sizeof line, "the scan's rim reaches the chest plane all round (within 0.01 mm)");
  info(line);
}

// ∫∫ (r³ - r_plane³)/3 cos ψ dψ dφ over the rays in front of the chest, r_plane = d / sin ψ;
// midpoint rule in φ, Gauss-Legendre (8 points) on 6 panels in ψ from the rim to the apex.
double ScannedBreast::raysVolume(double phiStart, double phiEnd) const {
  static constexpr double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                   -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                   0.7966664774136267,  0.9602898564975363};
  static constexpr double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                   0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                   0.2223810344533745, 0.1012285362903763};
  const int nPhi = std::max(8, static_cast<int>(std::ceil(180 * (phiEnd - phiStart) / (2 * kPi))));
  const double dPhi = (phiEnd - phiStart) / nPhi;
  double volume = 0;
  for (int m = 0; m < nPhi; ++m) {
    const double phi = phiStart + (m + 0.5) * dPhi;
    const double psiB = rimElevation(phi);
    const int panels = 6;
    const double panel = (kPi / 2 - psiB) / panels;
    double sum = 0;
    for (int p = 0; p < panels; ++p)
      for (int g = 0; g < 8; ++g) {
        const double psi = psiB + panel * (p + 0.5 + 0.5 * gx[g]);
        const double r = skinRadius(direction(psi, phi));
        const double rp = depth_ > 0 ? depth_ / std::sin(psi) : 0.0;
        sum += 0.5 * panel * gw[g] * std::max(0.0, r * r * r - rp * rp * rp) / 3 * std::cos(psi);
      }
    volume += sum * dPhi;
  }
  return volume;
}

std::pair<Vec3, Vec3> ScannedBreast::chestPlane(const scan::TriangleSurface& surface) const {
  if (chestPoints.isSet() && (chestPoint.isSet() || chestNormal.isSet()))
    fail(chestPoints,
         "give the chest plane one way: chestPoints (points marked on the chest), or chestPoint with "
         "chestNormal, or none of them (it is then fitted to the scan's rim)");
  if (chestPoint.isSet() != chestNormal.isSet())
    fail(
        chestPoint.isSet() ? "chestNormal" : "chestPoint",
        "give chestPoint and chestNormal together, or neither (the chest plane is then fitted to chestPoints, "
        "or to the scan's boundary)");
  if (chestPoint.isSet()) return {chestPoint(), chestNormal()};
  auto towardsNipple = [&](const scan::FittedPlane& plane) {
    return (nipple() - plane.point).dot(plane.normal) >= 0 ? plane.normal : Vec3(-plane.normal);
  };
  char line[480];
  if (chestPoints.isSet()) {
    const std::vector<double>& c = chestPoints();
    if (c.size() % 3 != 0 || c.size() < 9)
      fail(chestPoints, "needs at least 3 points, 3 numbers (x y z, scan coordinates) each: " +
                            std::to_string(c.size()) + " numbers given");
    std::vector<Vec3> points;
    for (std::size_t k = 0; k + 2 < c.size(); k += 3) points.emplace_back(c[k], c[k + 1], c[k + 2]);
    // Not on one line: the points' widest pair a, b, and the farthest point from the line ab
    // at least 2% of |ab| away from it.
    std::size_t a = 0, b = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      for (std::size_t j = i + 1; j < points.size(); ++j)
        if ((points[i] - points[j]).norm() > (points[a] - points[b]).norm()) a = i, b = j;
    const double length = (points[a] - points[b]).norm();
    double width = 0;
    if (length > 0)
      for (const Vec3& p : points)
        width = std::max(width, (p - points[a]).cross(points[b] - points[a]).norm() / length);
    const std::optional<scan::FittedPlane> plane = scan::fitPlane(points);
    if (!(length > 0) || !(width > 0.02 * length) || !plane)
      fail(chestPoints,
           "the " + std::to_string(points.size()) + " points lie (nearly) on one line (" +
               std::to_string(width) + " from the line through the two farthest apart, " +
               std::to_string(length) +
               " apart, scan units): mark at least 3 points around the breast, spread over the chest");
    const Vec3 normal = towardsNipple(*plane);
    double worst = 0;
    for (const Vec3& p : points) worst = std::max(worst, std::abs((p - plane->point).dot(normal)));
    std::snprintf(
        line, sizeof line,
        "chest plane fitted to the %zu chestPoints: chestPoint=\"%.6g %.6g %.6g\" chestNormal=\"%.4f %.4f "
        "%.4f\" (their RMS distance from it %.3g, the largest %.3g, scan units)",
        points.size(), plane->point.x(), plane->point.y(), plane->point.z(), normal.x(), normal.y(),
        normal.z(), plane->rmsDistance, worst);
    info(line);
    return {plane->point, normal};
  }
  const std::vector<scan::BoundaryLoop> loops = scan::boundaryLoops(surface);
  const scan::BoundaryLoop* loop = rimLoop(loops);
  std::vector<Vec3> rim;
  if (loop)
    for (int v : loop->vertices) rim.push_back(surface.vertices[v]);
  const std::optional<scan::FittedPlane> plane = scan::fitPlane(rim);
  if (!plane)
    fail(file,
         "the scan has no boundary to fit the chest plane to (it is closed, or its rim lies on a line): give "
         "chestPoint and chestNormal, or chestPoints");
  const Vec3 normal = towardsNipple(*plane);
  // The plane through the rim's most anterior point (the normal is the fit's): a ragged rim
  // then reaches the plane all round, and the breast is cut where the scan covers it.
  double front = -std::numeric_limits<double>::infinity();
  for (const Vec3& p : rim) front = std::max(front, (p - plane->point).dot(normal));
  const Vec3 point = plane->point + front * normal;
  std::snprintf(
      line, sizeof line,
      "chest plane fitted to the scan's rim (its longest boundary loop, %zu points): chestPoint=\"%.6g %.6g "
      "%.6g\" chestNormal=\"%.4f %.4f %.4f\" (through the rim's most anterior point, %.3g in front of the "
      "least-squares plane; the rim's RMS distance from that plane %.3g, scan units)",
      rim.size(), point.x(), point.y(), point.z(), normal.x(), normal.y(), normal.z(), front,
      plane->rmsDistance);
  info(line);
  return {point, normal};
}

void ScannedBreast::writeStageOutputs(const MechanicalState& state, RunContext& context) const {
  writeScanSkinFiles(*this, surfaceFormats_, *this, state, mesh_.region("skin").triangles,
                     "{stage}_skin_scan.stl", "{stage}_skin_scan.stl", context);
}

void ScannedBreast::init() {
  surfaceFormats_.clear();
  for (const std::string& word : surfaceFormats()) {
    const auto f = scan::surfaceFormatNamed(word);
    if (!f) fail(surfaceFormats, "unknown format '" + word + "' (allowed: stl, ply, obj; empty: none)");
    surfaceFormats_.push_back(*f);
  }
  const std::string path = file().resolved();
  scan::TriangleSurface surface;
  try {
    Progress::event(name(), "reading the scan " + path);
    surface = scan::readSurface(path);
    const scan::SurfaceRepairs repairs = scan::checkAndRepairSurface(surface);
    if (const std::string repaired = repairs.summary(); !repaired.empty())
      info("the scan was repaired: " + repaired);
  } catch (const InputError& e) {
    fail(file, e.what());
  }
  const auto [chestAt, chestOut] = chestPlane(surface);
  if (auto problem = scan::ScanFrame::problem(chestOut, up())) fail(problem->first, problem->second);
  frame_ = scan::ScanFrame::fromMarks(nipple(), chestAt, chestOut, up(), scale());
  if (!((nipple() - chestAt).dot(chestOut) > 0))
    fail(
        chestNormal,
        "the nipple lies on or behind the chest plane: chestNormal must point out of the chest, and chestPoint lie "
        "on the chest wall");
  std::vector<Vec3> model;
  model.reserve(surface.vertices.size());
  for (const Vec3& p : surface.vertices) model.push_back(frame_.toModel(p));
  checkUnits(model);
  fitCentre(model);
  mergeDistance_ = 1e-9 * nominalRadius_;
  const std::vector<scan::BoundaryLoop> loops = scan::boundaryLoops(surface);
  rays_ = std::make_unique<scan::SurfaceRays>(std::move(model), std::move(surface.triangles));
  checkHoles(loops);

  const double apexScan = (nipple() - frame_.origin).dot(frame_.axes.col(1)) * scale();
  double apex = 0;
  try {
    apex = skinRadius(Vec3(0, 1, 0)) - depth_;
    checkRays();
  } catch (const ScanRayError& e) {
    fail(file, "scan " + path + ": " + e.what());
  }
  if (!(apex > 0) || std::abs(apex - apexScan) > nippleTolerance())
    fail(nipple, "the nipple mark lies " + std::to_string(std::abs(apex - apexScan) * 1000) +
                     " mm from the skin along the axis (the skin there: " + scanPoint(Vec3(0, apex, 0)) +
                     " in the scan's coordinates), more than nippleTolerance " +
                     std::to_string(nippleTolerance() * 1000) + " mm: mark the nipple on the scan's skin");

  shape_.radius = nominalRadius_;
  shape_.truncation = depth_;
  incision.applyTo(shape_);
  shape_.skinRadius = [this](const Vec3& u) { return skinRadius(u); };
  if (auto problems = breast::shapeProblems(shape_); !problems.empty())
    fail(problems.front().first, problems.front().second);
  Progress::event(name(), "generating the mesh (resolution " + std::to_string(incision.resolution()) + ")");
  try {
    mesh_ = breast::generateBreastMesh(shape_, &info_);
    const double phiStart = incision.alphaR() * breast::BreastShape::degree;
    preoperativeVolume_ = raysVolume(0, 2 * kPi);
    incisedVolume_ = raysVolume(phiStart, phiStart + shape_.keptAngle());
  } catch (const ScanRayError& e) {
    fail(file, "scan " + path + ": " + e.what());
  } catch (const std::domain_error& e) {
    fail(file, e.what());
  } catch (const std::invalid_argument& e) {
    fail(incision.angularLayers, e.what());
  }

  char line[500];
  std::snprintf(
      line, sizeof line,
      "scan %s: %zu triangles; apex %.1f mm in front of the chest (nipple mark %.1f mm), centre %.1f mm "
      "behind it, fitted radius %.1f mm",
      path.c_str(), rays_->triangles().size(), apex * 1000, apexScan * 1000, depth_ * 1000,
      nominalRadius_ * 1000);
  info(line);
  std::snprintf(
      line, sizeof line,
      "%d nodes, %d tetrahedra (%d meridian x %d angular layers, %d next to the axis); volume %.1f mL "
      "(scan %.1f mL, before incision %.1f mL); min dihedral angle %.1f deg, max %.1f deg",
      mesh_.nodeCount(), mesh_.tetCount(), info_.meridianSubdivisions, info_.angularLayers, info_.axisLayers,
      mesh_.totalVolume() * 1e6, incisedVolume_ * 1e6, preoperativeVolume_ * 1e6,
      info_.quality.minDihedralDegrees, info_.quality.maxDihedralDegrees);
  info(line);
  if (info_.quality.minDihedralDegrees < 10)
    warn(
        "some tetrahedra are flat (min dihedral angle below 10 deg): see BreastGeometry's advice on angularLayers");
}

std::vector<ReportedQuantity> ScannedBreast::reportedQuantities() const {
  const double cap = preoperativeVolume_, incised = incisedVolume_;
  return {
      {"preoperativeVolume", cap, "m^3",
       "volume between the scanned skin and the chest plane before incision (quadrature over rays)"},
      {"incisedVolume", incised, "m^3", "the same over the kept range of phi (after the frontal wedge)"},
      {"removedVolume", cap - incised, "m^3",
       "volume of the removed frontal wedge: preoperative minus incised"},
      {"removedFraction", cap > 0 ? (cap - incised) / cap : 0.0, "",
       "removed volume over the preoperative volume"},
      {"meshVolume", mesh_.totalVolume(), "m^3", "volume of the generated mesh (incised)"},
  };
}

SUTURA_REGISTER_COMPONENT(
    ScannedBreast, "ScannedBreast", "loader",
    "Pre-operative breast from a 3-D surface scan (STL, OBJ, PLY) with the incisions of BreastGeometry, meshed in "
    "memory");

}  // namespace sutura
