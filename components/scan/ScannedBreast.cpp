#include "components/scan/ScannedBreast.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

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

// Before meshing: along 180 meridians, the rim must lie on the chest plane and every ray
// above it must cross the skin once (no hole, star-shaped).
void ScannedBreast::checkRays() {
  const Vec3 centre(0, -depth_, 0);
  const double rimTolerance = std::max(0.002, 0.02 * nominalRadius_);
  for (int m = 0; m < 180; ++m) {
    const double phi = 2 * kPi * (m + 0.5) / 180;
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
    const double psiB = rimElevation(phi);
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
  if (chestPoint.isSet() != chestNormal.isSet())
    fail(chestPoint.isSet() ? "chestNormal" : "chestPoint",
         "give chestPoint and chestNormal together, or neither (the chest plane is then fitted to the scan's "
         "boundary)");
  if (chestPoint.isSet()) return {chestPoint(), chestNormal()};
  std::vector<Vec3> rim;
  for (int v : scan::boundaryVertices(surface)) rim.push_back(surface.vertices[v]);
  const std::optional<scan::FittedPlane> plane = scan::fitPlane(rim);
  if (!plane)
    fail(file,
         "the scan has no boundary to fit the chest plane to (it is closed, or its rim lies on a line): give "
         "chestPoint and chestNormal");
  const Vec3 normal =
      (nipple() - plane->point).dot(plane->normal) >= 0 ? plane->normal : Vec3(-plane->normal);
  // The plane through the rim's most anterior point (the normal is the fit's): a ragged rim
  // then reaches the plane all round, and the breast is cut where the scan covers it.
  double front = -std::numeric_limits<double>::infinity();
  for (const Vec3& p : rim) front = std::max(front, (p - plane->point).dot(normal));
  const Vec3 point = plane->point + front * normal;
  char line[480];
  std::snprintf(line, sizeof line,
                "chest plane fitted to the scan's boundary (%zu points): chestPoint=\"%.6g %.6g %.6g\" "
                "chestNormal=\"%.4f %.4f %.4f\" (through the rim's most anterior point, %.3g in front of the "
                "least-squares plane; the rim's RMS distance from that plane %.3g, scan units)",
                rim.size(), point.x(), point.y(), point.z(), normal.x(), normal.y(), normal.z(), front,
                plane->rmsDistance);
  info(line);
  return {point, normal};
}

void ScannedBreast::init() {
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
  rays_ = std::make_unique<scan::SurfaceRays>(std::move(model), std::move(surface.triangles));

  const double apexScan = (nipple() - frame_.origin).dot(frame_.axes.col(1)) * scale();
  double apex = 0;
  try {
    apex = skinRadius(Vec3(0, 1, 0)) - depth_;
    checkRays();
  } catch (const ScanRayError& e) {
    fail(file, e.what());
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
    fail(file, e.what());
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
