#include "components/breast/BreastMeshGenerator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>

#include "framework/base/MemoryBudget.h"
#include "framework/mechanics/mesh/SurfaceExtraction.h"

namespace sutura::breast {
namespace {

constexpr double kPi = std::numbers::pi;

// The meridian half-section as a curvilinear triangle O (axis foot) - B (rim) - A (apex),
// sides O-B on the trunk plane, O-A on the axis, B-A on the skin. A lattice point with
// barycentric weights (λB, λA) maps to the straight triangle plus the bulge of the arc,
// blended linearly (exact on all three sides). The arc is the skin seen from the centre
// (0, -d, 0) at elevations ψ in [ψB, π/2], uniform in ψ: on the sphere its radius is R
// (uniform in arc length); with a radial profile (BreastShape::skinRadius) it is the
// profile's along each ray, and section(φ) gives the meridian's own ψB, a and h.
struct Meridian {
  double R, d, a, h, psiB;
  const std::function<double(const Vec3&)>* profile = nullptr;  // null: the sphere
  double phi = 0;                                               // of this section (profile only)
  double rimOffset = 0;  // y of the skin at ψB (profile only: a ragged scan edge), faded out along the arc
  double grading = 1;    // BreastShape::rimGrading
  explicit Meridian(const BreastShape& s)
      : R(s.radius),
        d(s.truncation),
        a(s.baseRadius()),
        h(s.apexHeight()),
        psiB(std::asin(s.truncation / s.radius)),
        profile(s.skinRadius ? &s.skinRadius : nullptr),
        grading(s.rimGrading) {}
  double arcLength() const { return R * (kPi / 2 - psiB); }
  // Skin radius at elevation ψ in this section.
  double skin(double psi) const {
    if (!profile) return R;
    return (*profile)(Vec3(-std::cos(psi) * std::sin(phi), std::sin(psi), -std::cos(psi) * std::cos(phi)));
  }
  // The section at φ: for the sphere the same; with a profile the rim elevation ψB (the ray
  // that meets the skin on y = 0: r(ψ) sin ψ = d, by bisection), base radius and height.
  Meridian section(double phiOfSection) const {
    Meridian m = *this;
    if (!profile) return m;
    m.phi = phiOfSection;
    double lo = 0, hi = kPi / 2;
    if (d > 0)
      for (int it = 0; it < 40; ++it) {  // to 1e-12 rad; rimOffset takes what is left
        const double mid = 0.5 * (lo + hi);
        (m.skin(mid) * std::sin(mid) < d ? lo : hi) = mid;
      }
    m.psiB = d > 0 ? hi : 0.0;  // the side that meets the skin in front of the chest
    m.a = m.skin(m.psiB) * std::cos(m.psiB);
    m.rimOffset = m.skin(m.psiB) * std::sin(m.psiB) - d;
    m.h = m.skin(kPi / 2) - d;
    return m;
  }
  // Rim grading: the lattice point at lattice distance t = 1 - λB from the rim B moves along
  // its ray from B to g(t), with g' = c (1/G + (1 - 1/G) min(t/τ, 1)), τ = 1/2 and c making
  // g(1) = 1. So the elements at the rim are G/c times smaller than the uniform lattice's,
  // growing linearly to c times larger over half the section (c = 1/(1 - τ(1 - 1/G)/2):
  // 1.2 for G = 3); the sides of the section map onto themselves and the axis is unchanged.
  double gradedDistance(double t) const {
    constexpr double tau = 0.5;
    const double G = grading, c = 1 / (1 - tau * (1 - 1 / G) / 2);
    if (t <= tau) return c * (t / G + (1 - 1 / G) * t * t / (2 * tau));
    return c * (tau / G + (1 - 1 / G) * tau / 2 + (t - tau));
  }
  // λB of the base lattice point λB after grading (ρ = a times it on the nominal section).
  double gradedBase(double lB) const { return grading > 1 && lB < 1 ? 1 - gradedDistance(1 - lB) : lB; }
  // (ρ, y) of the lattice point.
  Vec2 map(double lB, double lA) const {
    if (grading > 1) {
      const double t = 1 - lB;
      if (t > 1e-14) {
        const double g = gradedDistance(t);
        lA *= g / t;
        lB = 1 - g;
      }
    }
    Vec2 p(lB * a, lA * h);
    const double s = lB + lA;
    if (s > 1e-14) {
      const double t = lA / s;  // 0 at the rim B, 1 at the apex A, uniform in ψ
      const double psi = psiB + t * (kPi / 2 - psiB);
      const double r = skin(psi);
      const Vec2 arc(r * std::cos(psi), -d + r * std::sin(psi) - (1 - t) * rimOffset);
      const Vec2 chord((1 - t) * a, t * h);
      p += s * (arc - chord);
    }
    return p;
  }
};

// Deterministic uniform numbers in [-1, 1] (std distributions differ between libraries).
class Uniform {
 public:
  explicit Uniform(unsigned seed) : engine_(seed) {}
  double operator()() { return 2.0 * (static_cast<double>(engine_()) / 4294967296.0) - 1.0; }

 private:
  std::mt19937 engine_;
};

double degrees(double rad) { return rad * 180.0 / kPi; }

Region makeRegion(std::string name, RegionKind kind) {
  Region r;
  r.name = std::move(name);
  r.kind = kind;
  return r;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> shapeProblems(const BreastShape& s) {
  std::vector<std::pair<std::string, std::string>> p;
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(s.radius) || s.radius <= 0) p.push_back({"radius", "must be a positive length (m)"});
  if (!finite(s.truncation) || s.truncation < 0 || !(s.truncation < 0.95 * s.radius))
    p.push_back({"truncation",
                 "must be in [0, 0.95 radius): the sphere centre lies at or behind the trunk plane and "
                 "the breast keeps some height"});
  if (!finite(s.alphaLeftDeg) || s.alphaLeftDeg < 0 || s.alphaLeftDeg > 120)
    p.push_back({"alphaL", "must be in [0, 120] degrees"});
  if (!finite(s.alphaRightDeg) || s.alphaRightDeg < 0 || s.alphaRightDeg > 120)
    p.push_back({"alphaR", "must be in [0, 120] degrees"});
  if (finite(s.alphaLeftDeg) && finite(s.alphaRightDeg) && s.alphaLeftDeg + s.alphaRightDeg > 240)
    p.push_back(
        {"alphaR", "alphaL + alphaR must not exceed 240 degrees (at least a third of the breast is kept)"});
  if (s.meridianSubdivisions < 2 || s.meridianSubdivisions > 200)
    p.push_back({"resolution", "must be an integer in [2, 200]"});
  if (s.angularLayers != 0 && (s.angularLayers < 3 || s.angularLayers > 2000))
    p.push_back({"angularLayers", "must be 0 (automatic) or an integer in [3, 2000]"});
  if (!finite(s.rearLeftDeg) || s.rearLeftDeg < 0) p.push_back({"rearAngleLeft", "must be >= 0 degrees"});
  if (!finite(s.rearRightDeg) || s.rearRightDeg < 0) p.push_back({"rearAngleRight", "must be >= 0 degrees"});
  if (finite(s.rearLeftDeg) && finite(s.rearRightDeg) && finite(s.alphaLeftDeg) && finite(s.alphaRightDeg) &&
      s.rearLeftDeg + s.rearRightDeg > 0.8 * degrees(s.keptAngle()))
    p.push_back({"rearAngleLeft",
                 "rearAngleLeft + rearAngleRight must leave a fixed back: at most 80% of the kept "
                 "angle 360 - alphaL - alphaR"});
  if (!finite(s.rearInnerRadius) || s.rearInnerRadius < 0 ||
      (s.radius > 0 && s.truncation >= 0 && s.truncation < s.radius && !(s.rearInnerRadius < s.baseRadius())))
    p.push_back({"rearInnerRadius", "must be in [0, base radius sqrt(radius² - truncation²)) m"});
  if (!finite(s.perturbation) || s.perturbation < 0 || s.perturbation > 0.25)
    p.push_back({"perturbation", "must be in [0, 0.25] (fraction of a meridian step)"});
  if (!finite(s.rimGrading) || s.rimGrading < 1 || s.rimGrading > 8)
    p.push_back({"rimGrading", "must be in [1, 8] (1 = a uniform meridian lattice)"});
  if (s.meridianSubdivisionsLeft != 0) {
    const int n = s.meridianSubdivisions, nL = s.meridianSubdivisionsLeft;
    if (nL < 2 || nL > 200 || (nL != n && nL != 2 * n && 2 * nL != n))
      p.push_back(
          {"resolutionLeft",
           "must be 0 (the same as resolution), resolution, twice it or half of it (the halves meet in a "
           "layer where each triangle of the coarser one faces 4 of the finer one)"});
    else if (s.twoResolutions()) {
      if (s.angularLayers != 0)
        p.push_back({"angularLayers",
                     "must be 0 (automatic) when resolutionLeft differs from resolution: each half gets the "
                     "layers of its own resolution"});
      if (finite(s.rearLeftDeg) && finite(s.rearRightDeg) && finite(s.alphaLeftDeg) &&
          finite(s.alphaRightDeg) && std::max(s.rearLeftDeg, s.rearRightDeg) > 0.4 * degrees(s.keptAngle()))
        p.push_back({"rearAngleLeft",
                     "with two resolutions each rear sector must lie in its own half: rearAngleLeft and "
                     "rearAngleRight at most 40% of the kept angle 360 - alphaL - alphaR"});
    }
  }
  return p;
}

namespace {

// Meridian spacing: the mean lattice step over the three sides of the section.
double meridianSpacing(const BreastShape& s) {
  const Meridian m(s);
  return (m.a + m.h + m.arcLength()) / (3.0 * s.meridianSubdivisions);
}

// How many times 2 divides v (v > 0).
int twos(int v) {
  int p = 0;
  for (; v > 0 && v % 2 == 0; v /= 2) ++p;
  return p;
}

// The coarsening level m_i of each lattice column i (0 = the axis, unused): its φ layers are
// 2^m_i layers of the outer (fine) ones wide. The largest m with ρ_i 2^m Δφ <= the meridian
// spacing, ρ_i = i a / n the column's smallest radius (at the base), so that elements near the
// axis are no thinner in φ than they are long; the rim column n stays fine (the fold).
std::vector<int> wantedLevels(const BreastShape& s, int layers) {
  const int n = s.meridianSubdivisions;
  const double step = s.keptAngle() / layers, spacing = meridianSpacing(s);
  const Meridian mer(s);
  std::vector<int> level(n + 1, 0);
  for (int i = 1; i < n; ++i) {
    const double rho =
        mer.grading > 1 ? mer.gradedBase(double(i) / n) * s.baseRadius() : i * s.baseRadius() / n;
    while (rho * step * double(2 << level[i]) <= spacing) ++level[i];
  }
  return level;
}

// The levels of a mirror-symmetric shape leave φ = π (layer layers/2) a boundary in every
// column, so that mirror-image nodes never share an element.
int symmetryTwos(const BreastShape& s) { return s.mirrorSymmetric() ? 1 : 0; }

}  // namespace

int automaticAngularLayers(const BreastShape& s) {
  const Meridian m(s);
  // The φ step at the rim (radius a) equals the meridian spacing, so that the azimuth is
  // refined like the meridian where the released sectors and cut faces are (at half that
  // density the families study measured 2 layers per released sector and twice the
  // cross-family field difference: docs/studies/families.md).
  const int wanted = std::max(3, static_cast<int>(std::lround(s.keptAngle() * m.a / meridianSpacing(s))));
  // A multiple of the widest merged layer near the axis (times 2 for a symmetric shape), if
  // that is within 1/8 of the wanted count; else merge fewer.
  const std::vector<int> level = wantedLevels(s, wanted);
  const int evenTwos = symmetryTwos(s);
  for (int q = *std::max_element(level.begin(), level.end()) + evenTwos;; --q) {
    const int unit = 1 << q;
    const int layers = unit * std::max(1, static_cast<int>(std::lround(double(wanted) / unit)));
    if (q <= evenTwos || std::abs(layers - wanted) <= wanted / 8.0) return std::max(layers, 3);
  }
}

namespace {

// ---------------------------------------------------------------------------------------
// generateBreastMesh in stages, each a seam of its own:
//   planLayers       the φ layers: their count, boundaries, rear sectors and the
//                    coarsening of each lattice column (where per-side resolutions go)
//   Lattice          the numbering of the nodes (i, j, k)
//   latticeOffsets   the optional perturbation of the lattice
//   placeNodes       lattice -> space (the meridian section swept in φ: where another
//                    surface, e.g. star-shaped, would map its points)
//   TetBuilder       the tetrahedra of every swept lattice triangle
//   add*Regions      named surfaces, curves and points for the scenes
// ---------------------------------------------------------------------------------------

// The φ layers and the width of every lattice column's layers.
struct LayerPlan {
  int n = 0;                // meridian subdivisions
  int layers = 0;           // fine φ layers
  int iInner = 0;           // first lattice column of the rear slit
  int iInnerLeft = -1;      // the left one's where the halves differ (-1: iInner)
  int mR = 0, mL = 0;       // layers under the right / left rear face
  std::vector<int> level;   // coarsening level of column i
  std::vector<int> width;   // of column i's layers, in fine layers: 2^level
  std::vector<double> phi;  // layer boundaries, rad
};

// Rear layer counts multiples of 2^c for the largest c (at most the inner column's level)
// that keeps the rear layers within [1/2, 1] of the nominal width (rounded up: a released
// sector, next to a cut face, is never coarser in φ than the rest and gains layers as the
// count grows; the back between the sectors takes the wider layers); returns c.
int planRearLayers(const BreastShape& s, LayerPlan& plan, double nominal) {
  const double betaR = s.rearRightDeg * BreastShape::degree, betaL = s.rearLeftDeg * BreastShape::degree;
  const int layers = plan.layers;
  int& mR = plan.mR;
  int& mL = plan.mL;
  auto rearLayers = [&](double beta, int unit) {
    return beta > 0 ? unit * std::max(1, static_cast<int>(std::ceil(beta / (nominal * unit) - 1e-9))) : 0;
  };
  auto fits = [&](double beta, int count) {
    return count == 0 || (beta / count >= nominal / 2 && beta / count <= nominal * (1 + 1e-9));
  };
  int c = plan.level[std::max(plan.iInner, 1)];
  for (; c > 0; --c) {
    mR = rearLayers(betaR, 1 << c);
    mL = rearLayers(betaL, 1 << c);
    if (fits(betaR, mR) && fits(betaL, mL) && layers - mR - mL >= 1) break;
  }
  if (c == 0) {
    mR = rearLayers(betaR, 1);
    mL = rearLayers(betaL, 1);
    while (layers - mR - mL < 1) (mR >= mL ? mR : mL)--;
  }
  return c;
}

// φ of each layer boundary: uniform, except that the rear sectors' edges fall on layers.
// Where the rear slit runs (columns i >= iInner) they must be boundaries of the coarse
// layers too, so those columns are coarsened to the rear layers' unit.
LayerPlan planLayers(const BreastShape& s, const Meridian& mer) {
  LayerPlan plan;
  const int n = plan.n = s.meridianSubdivisions;
  const int layers = plan.layers = s.angularLayers > 0 ? s.angularLayers : automaticAngularLayers(s);
  // At most 6 tetrahedra per meridian cell and layer: refuse before allocating what cannot fit.
  checkMemoryEstimate(tetMeshRunBytes(double(n + 1) * (n + 1) * (layers + 1), 6.0 * n * n * layers),
                      "a breast mesh of resolution " + std::to_string(n) + " and " + std::to_string(layers) +
                          " angular layers",
                      {}, {}, "resolution");
  const double theta = s.keptAngle();
  const double phiStart = s.alphaRightDeg * BreastShape::degree;
  // The first base node at or beyond rearInnerRadius (rounded up to a meridian node).
  plan.iInner = std::clamp(static_cast<int>(std::ceil(s.rearInnerRadius / (mer.a / n) - 1e-9)), 0, n - 1);
  if (mer.grading > 1) {
    plan.iInner = 0;
    while (plan.iInner < n - 1 &&
           mer.gradedBase(double(plan.iInner) / n) * mer.a < s.rearInnerRadius - 1e-9 * mer.a)
      ++plan.iInner;
  }

  // Coarsening levels per column, limited by what the layer count allows.
  std::vector<int>& level = plan.level = wantedLevels(s, layers);
  const int maxLevel = std::max(0, twos(layers) - symmetryTwos(s));
  for (int& m : level) m = std::min(m, maxLevel);

  const double nominal = theta / layers;
  const double betaR = s.rearRightDeg * BreastShape::degree, betaL = s.rearLeftDeg * BreastShape::degree;
  if (s.hasRearCut()) {
    const int c = planRearLayers(s, plan, nominal);
    for (int i = plan.iInner; i <= n; ++i) level[i] = std::min(level[i], c);
  }
  const int mR = plan.mR, mL = plan.mL;
  if ((betaR > 0 && mR == 0) || (betaL > 0 && mL == 0))
    throw std::invalid_argument("too few angular layers (" + std::to_string(layers) +
                                ") for two rear sectors and the back between them; give more angularLayers");
  // Neighbouring columns differ by one level at most (2:1 interfaces).
  for (int i = n - 1; i >= 1; --i) level[i] = std::min(level[i], level[i + 1] + 1);
  plan.width.resize(n + 1);
  for (int i = 0; i <= n; ++i) plan.width[i] = 1 << level[i];

  plan.phi.resize(layers + 1);
  const int mid = layers - mR - mL;
  for (int k = 0; k <= layers; ++k) {
    if (k <= mR && mR > 0)
      plan.phi[k] = phiStart + betaR * k / mR;
    else if (k >= layers - mL && mL > 0)
      plan.phi[k] = phiStart + theta - betaL * (layers - k) / mL;
    else
      plan.phi[k] = phiStart + betaR + (theta - betaR - betaL) * (k - mR) / mid;
  }
  return plan;
}

// Lattice nodes (i, j), i + j <= n: i along the base O->B, j along the axis O->A.
// Axis nodes (i = 0) are shared by every layer; column i has nodes on the layer
// boundaries k that are multiples of width[i]. Numbered layer by layer.
class Lattice {
 public:
  explicit Lattice(const LayerPlan& plan) : n_(plan.n), local_((n_ + 1) * (n_ + 1), -1) {
    for (int i = 1; i <= n_; ++i)
      for (int j = 0; i + j <= n_; ++j) local_[i * (n_ + 1) + j] = perLayer_++;
    index_.assign((plan.layers + 1) * perLayer_, -1);
    nodeCount_ = axisCount();
    for (int k = 0; k <= plan.layers; ++k)
      for (int i = 1; i <= n_; ++i)
        if (k % plan.width[i] == 0)
          for (int j = 0; i + j <= n_; ++j) index_[k * perLayer_ + lat(i, j)] = nodeCount_++;
  }
  int axisCount() const { return n_ + 1; }
  int perLayer() const { return perLayer_; }  // off-axis lattice points of one layer
  int nodeCount() const { return nodeCount_; }
  // Index of the off-axis lattice point (i, j), i > 0, within a layer.
  int lat(int i, int j) const { return local_[i * (n_ + 1) + j]; }
  // Mesh node of (i, j) on layer boundary k (axis nodes: j, on every layer).
  int node(int i, int j, int k) const { return i == 0 ? j : index_[k * perLayer_ + lat(i, j)]; }

 private:
  int n_;
  std::vector<int> local_;
  std::vector<int> index_;
  int perLayer_ = 0;
  int nodeCount_ = 0;
};

// Perturbation: a fixed random offset per lattice node in lattice coordinates, kept on
// its boundary side (applied scaled by the layer fraction in placeNodes).
std::vector<Vec2> latticeOffsets(const BreastShape& s, const Lattice& lattice) {
  const int n = s.meridianSubdivisions;
  std::vector<Vec2> offset(lattice.perLayer(), Vec2::Zero());
  if (s.perturbation <= 0) return offset;
  Uniform random(s.seed);
  for (int i = 1; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const double u = random(), v = random();
      Vec2 o(u, v);
      if (i == n && j == 0)
        o.setZero();  // rim corner B
      else if (j == 0)
        o = Vec2(u, 0);  // base: slide along the base
      else if (i + j == n)
        o = Vec2(u, -u) * 0.5;  // skin: slide along the arc
      offset[lattice.lat(i, j)] = o * (s.perturbation / n);
    }
  return offset;
}

// What each mesh node is in the lattice, for the tetrahedra and the regions.
struct NodeTags {
  std::vector<int> layer, i, j;     // layer -1 for the axis nodes
  std::vector<std::int64_t> order;  // the order that decides every diagonal
};

// The layer boundary of angle ph (placeNodes places axis nodes at 0, others at plan.phi[k]).
int sectionOf(double ph, const LayerPlan& plan) {
  const auto it = std::lower_bound(plan.phi.begin(), plan.phi.end(), ph - 1e-12);
  return it == plan.phi.end() ? 0 : static_cast<int>(it - plan.phi.begin());
}

// With a radial profile, a section whose lattice triangles do not all keep their orientation
// would fold the mesh: refused with the meridian and the point (model coordinates, m).
void checkSections(const std::vector<Meridian>& section, const LayerPlan& plan,
                   const std::vector<Vec2>& offset, const Lattice& lattice) {
  const int n = plan.n;
  for (size_t k = 0; k < section.size(); ++k) {
    const double frac = double(k) / plan.layers;
    auto at = [&](int i, int j) {
      const Vec2 o = i > 0 ? Vec2(offset[lattice.lat(i, j)] * frac) : Vec2(Vec2::Zero());
      return section[k].map(double(i) / n + o.x(), double(j) / n + o.y());
    };
    auto area = [](const Vec2& p, const Vec2& q, const Vec2& r) {
      return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        const Vec2 p = at(i, j), q = at(i + 1, j), r = at(i, j + 1);
        bool bad = !(area(p, q, r) > 0);
        if (!bad && i + j + 2 <= n) bad = !(area(q, at(i + 1, j + 1), r) > 0);
        if (bad) {
          const double ph = section[k].phi;
          const Vec3 point(-q.x() * std::sin(ph), q.y(), -q.x() * std::cos(ph));
          throw std::domain_error("the meridian section at phi = " + std::to_string(degrees(ph)) +
                                  " deg folds near the point (" + std::to_string(point.x()) + ", " +
                                  std::to_string(point.y()) + ", " + std::to_string(point.z()) +
                                  ") m: the skin is not star-shaped about the centre (0, -d, 0) there");
        }
      }
  }
}

// Positions of every node, and their tags. The order (|2k - layers|, lattice node, k), axis
// nodes first, is invariant under the mirror k -> layers - k up to the last key, which only
// decides between a node and its mirror image: for a symmetric shape those never share an
// element (layers/2 is a boundary of every column), so the tetrahedra are mirror images too.
// The offsets are scaled by the layer fraction k/layers (0 at the right face, full at the
// left face), so neighbouring layers differ little and the faces do not match.
NodeTags placeNodes(const Meridian& mer, const LayerPlan& plan, const Lattice& lattice,
                    const std::vector<Vec2>& offset, TetMesh& mesh) {
  const int n = plan.n, layers = plan.layers, nodeCount = lattice.nodeCount();
  mesh.points.resize(3, nodeCount);
  NodeTags tags;
  tags.layer.assign(nodeCount, -1);
  tags.i.assign(nodeCount, 0);
  tags.j.assign(nodeCount, 0);
  tags.order.resize(nodeCount);
  // One section per layer boundary (the sphere's are all alike; a profile's differ).
  std::vector<Meridian> section;
  for (int k = 0; k <= layers; ++k) section.push_back(mer.section(plan.phi[k]));
  if (mer.profile) checkSections(section, plan, offset, lattice);
  auto place = [&](int g, int i, int j, double lB, double lA, double ph) {
    const Vec2 m = mer.profile ? section[sectionOf(ph, plan)].map(lB, lA) : mer.map(lB, lA);
    mesh.points.col(g) = Vec3(-m.x() * std::sin(ph), m.y(), -m.x() * std::cos(ph));
    tags.i[g] = i;
    tags.j[g] = j;
  };
  for (int j = 0; j <= n; ++j) {
    place(j, 0, j, 0.0, double(j) / n, 0.0);
    tags.order[j] = j - lattice.axisCount();
  }
  const int perLayer = lattice.perLayer();
  for (int k = 0; k <= layers; ++k)
    for (int i = 1; i <= n; ++i)
      if (k % plan.width[i] == 0)
        for (int j = 0; i + j <= n; ++j) {
          const int g = lattice.node(i, j, k);
          const Vec2 o = offset[lattice.lat(i, j)] * (double(k) / layers);
          place(g, i, j, double(i) / n + o.x(), double(j) / n + o.y(), plan.phi[k]);
          tags.layer[g] = k;
          tags.order[g] =
              (std::int64_t(std::abs(2 * k - layers)) * perLayer + lattice.lat(i, j)) * (layers + 1) + k;
        }
  // Exact positions where they matter: the rim on y = 0, the skin on the sphere.
  for (int k = 0; k <= layers; ++k) mesh.points(1, lattice.node(n, 0, k)) = 0.0;
  mesh.points.col(n) = Vec3(0, section[0].h, 0);
  return tags;
}

// The tetrahedra: every lattice triangle swept over its columns' layer, as a prism, a
// pyramid or tetrahedron at the axis, or the 4-5 tetrahedra of a 2:1 interface. Every
// quadrilateral is cut along the diagonal through its first node in NodeTags::order, so
// that the faces shared by neighbours agree.
class TetBuilder {
 public:
  using Lattice2 = std::array<int, 2>;  // (i, j)

  TetBuilder(const LayerPlan& plan, const Lattice& lattice, const NodeTags& tags, TetMesh& mesh)
      : plan_(plan), lattice_(lattice), order_(tags.order), mesh_(mesh) {}

  void build() {
    const int n = plan_.n;
    for (int k = 0; k < plan_.layers; ++k)
      for (int i = 0; i < n; ++i)
        for (int j = 0; i + j < n; ++j) {
          const std::array<Lattice2, 3> lower{{{i, j}, {i + 1, j}, {i, j + 1}}};
          if (k % elementWidth(lower) == 0) sweep(lower, k);
          if (i + j + 2 > n) continue;
          const std::array<Lattice2, 3> upper{{{i + 1, j}, {i + 1, j + 1}, {i, j + 1}}};
          if (k % elementWidth(upper) == 0) sweep(upper, k);
        }
  }

 private:
  bool before(int a, int b) const { return order_[a] < order_[b]; }
  int first(int a, int b) const { return before(a, b) ? a : b; }
  int width(const Lattice2& p) const { return plan_.width[p[0]]; }

  void addTet(std::array<int, 4> t) {
    Mat3 D;
    for (int c = 0; c < 3; ++c) D.col(c) = mesh_.points.col(t[c + 1]) - mesh_.points.col(t[0]);
    if (D.determinant() < 0) std::swap(t[1], t[2]);
    mesh_.tets.push_back(t);
  }

  // Pyramid over the quadrilateral a-b-c-d (cyclic), split along the diagonal through its
  // first node in the order: the same rule as the prisms', so shared quadrilaterals agree.
  void pyramid(int apex, int a, int b, int c, int d) {
    const int f = first(first(a, b), first(c, d));
    if (f == a || f == c) {
      addTet({apex, a, b, c});
      addTet({apex, a, c, d});
    } else {
      addTet({apex, a, b, d});
      addTet({apex, b, c, d});
    }
  }

  // Prism b-t into 3 tetrahedra (Dompierre et al. 1999): each quadrilateral's diagonal
  // through its first node.
  void prism(const std::array<int, 3>& b, const std::array<int, 3>& t) {
    std::array<int, 6> v{b[0], b[1], b[2], t[0], t[1], t[2]};
    const int at = static_cast<int>(
        std::min_element(v.begin(), v.end(), [this](int x, int y) { return before(x, y); }) - v.begin());
    if (at >= 3) v = {t[0], t[1], t[2], b[0], b[1], b[2]};  // the first goes to the bottom
    const int r = at % 3;
    std::array<int, 6> w;
    for (int q = 0; q < 3; ++q) {
      w[q] = v[(q + r) % 3];
      w[3 + q] = v[3 + (q + r) % 3];
    }
    if (before(first(w[1], w[5]), first(w[2], w[4]))) {
      addTet({w[0], w[1], w[2], w[5]});
      addTet({w[0], w[1], w[5], w[4]});
    } else {
      addTet({w[0], w[1], w[2], w[4]});
      addTet({w[0], w[4], w[2], w[5]});
    }
    addTet({w[0], w[4], w[5], w[3]});
  }

  // The lattice triangle is swept over [φ_k, φ_k+w], w the widest layer of its columns.
  int elementWidth(const std::array<Lattice2, 3>& tri) const {
    int w = 0;
    for (const Lattice2& p : tri)
      if (p[0] > 0) w = std::max(w, width(p));
    return w;
  }

  int at(const Lattice2& p, int k) const { return lattice_.node(p[0], p[1], k); }

  void sweep(std::array<Lattice2, 3> tri, int k) {
    const int w = elementWidth(tri);
    int onAxis = 0, coarse = 0;
    for (const Lattice2& p : tri) {
      onAxis += p[0] == 0;
      coarse += p[0] > 0 && width(p) == w;
    }
    if (onAxis > 0) return sweepAtAxis(tri, k, w, onAxis);
    if (coarse == 3)
      return prism({at(tri[0], k), at(tri[1], k), at(tri[2], k)},
                   {at(tri[0], k + w), at(tri[1], k + w), at(tri[2], k + w)});
    sweepInterface(tri, k, w, coarse);
  }

  // Next to the axis (the other nodes in column 1): axis nodes first.
  void sweepAtAxis(std::array<Lattice2, 3> tri, int k, int w, int onAxis) {
    while (tri[0][0] != 0 || (onAxis == 2 && tri[1][0] != 0))
      std::rotate(tri.begin(), tri.begin() + 1, tri.end());
    if (onAxis == 2) return addTet({at(tri[0], k), at(tri[1], k), at(tri[2], k), at(tri[2], k + w)});
    pyramid(at(tri[0], k), at(tri[1], k), at(tri[2], k), at(tri[2], k + w), at(tri[1], k + w));
  }

  // A 2:1 interface: coarse nodes on k and k + w only, fine ones also on k + w/2.
  void sweepInterface(std::array<Lattice2, 3> tri, int k, int w, int coarse) {
    const int h = k + w / 2, e = k + w;
    if (coarse == 1) {
      while (width(tri[0]) != w) std::rotate(tri.begin(), tri.begin() + 1, tri.end());
      const Lattice2 &p = tri[0], &q = tri[1], &r = tri[2];
      pyramid(at(p, k), at(q, k), at(r, k), at(r, h), at(q, h));
      pyramid(at(p, e), at(q, h), at(r, h), at(r, e), at(q, e));
      return addTet({at(p, k), at(p, e), at(q, h), at(r, h)});
    }
    while (width(tri[2]) == w) std::rotate(tri.begin(), tri.begin() + 1, tri.end());
    const Lattice2 &p = tri[0], &pp = tri[1], &q = tri[2];
    addTet({at(p, k), at(pp, k), at(q, k), at(q, h)});
    addTet({at(p, e), at(pp, e), at(q, h), at(q, e)});
    pyramid(at(q, h), at(p, k), at(pp, k), at(pp, e), at(p, e));
  }

  const LayerPlan& plan_;
  const Lattice& lattice_;
  const std::vector<std::int64_t>& order_;
  TetMesh& mesh_;
};

// The volume and the surface regions, from the outward boundary: a triangle is on the
// base (back, or a rear face), the sphere (skin) or a cut face by where its nodes are.
void addVolumeAndSurfaceRegions(const LayerPlan& plan, const NodeTags& tags, TetMesh& mesh) {
  const int n = plan.n, layers = plan.layers, mR = plan.mR, mL = plan.mL;
  const int iInnerR = plan.iInner, iInnerL = plan.iInnerLeft >= 0 ? plan.iInnerLeft : plan.iInner;
  Region all = makeRegion("all", RegionKind::Volume);
  for (int t = 0; t < mesh.tetCount(); ++t) all.tets.push_back(t);
  Region skin = makeRegion("skin", RegionKind::Surface), back = makeRegion("back", RegionKind::Surface),
         cutL = makeRegion("cutLeft", RegionKind::Surface),
         cutR = makeRegion("cutRight", RegionKind::Surface),
         cuts = makeRegion("cutFaces", RegionKind::Surface),
         rearL = makeRegion("rearLeft", RegionKind::Surface),
         rearR = makeRegion("rearRight", RegionKind::Surface),
         chassaignac = makeRegion("chassaignac", RegionKind::Surface);
  for (const auto& tri : mesh::boundaryOfMesh(mesh)) {
    bool base = true, sphere = true, right = true, left = true, innerR = true, innerL = true;
    int kMin = layers, kMax = 0;
    for (int g : tri) {
      base &= tags.j[g] == 0;
      sphere &= tags.i[g] + tags.j[g] == n;
      right &= tags.layer[g] <= 0;
      left &= tags.layer[g] == -1 || tags.layer[g] == layers;
      innerR &= tags.i[g] >= iInnerR;
      innerL &= tags.i[g] >= iInnerL;
      if (tags.layer[g] >= 0) kMin = std::min(kMin, tags.layer[g]), kMax = std::max(kMax, tags.layer[g]);
    }
    if (base) {
      chassaignac.triangles.push_back(tri);
      if (mR > 0 && innerR && kMax <= mR)
        rearR.triangles.push_back(tri);
      else if (mL > 0 && innerL && kMin >= layers - mL)
        rearL.triangles.push_back(tri);
      else
        back.triangles.push_back(tri);
    } else if (sphere)
      skin.triangles.push_back(tri);
    else if (right)
      cutR.triangles.push_back(tri), cuts.triangles.push_back(tri);
    else if (left)
      cutL.triangles.push_back(tri), cuts.triangles.push_back(tri);
    else
      throw std::logic_error("generateBreastMesh: unclassified boundary triangle");
  }
  for (Region* r : {&all, &skin, &back, &cutL, &cutR, &cuts, &chassaignac}) mesh.addRegion(std::move(*r));
  if (mL > 0) mesh.addRegion(std::move(rearL));
  if (mR > 0) mesh.addRegion(std::move(rearR));
}

// The curves as node chains (the mesh's curve regions, edges in chain order) and the apex.
struct Outline {
  std::vector<int> axis;                     // from the apex A to the chest
  std::vector<int> sutureRight, sutureLeft;  // from A to the rim
  std::vector<int> baseRight, baseLeft;      // from the axis to the rim
  std::vector<int> rearRight, rearLeft;      // inner end to the rim; empty without that rear cut
  std::vector<int> fold;                     // the rim, right face round to the left face
  int apex = 0;
};

Outline latticeOutline(const LayerPlan& plan, const Lattice& lattice) {
  const int n = plan.n, layers = plan.layers, iInner = plan.iInner;
  Outline o;
  for (int j = n; j >= 0; --j) o.axis.push_back(lattice.node(0, j, 0));
  for (int i = 0; i <= n; ++i) {
    o.sutureRight.push_back(lattice.node(i, n - i, 0));
    o.sutureLeft.push_back(lattice.node(i, n - i, layers));
    o.baseRight.push_back(lattice.node(i, 0, 0));
    o.baseLeft.push_back(lattice.node(i, 0, layers));
  }
  if (plan.mR > 0) o.rearRight.assign(o.baseRight.begin() + iInner, o.baseRight.end());
  if (plan.mL > 0) o.rearLeft.assign(o.baseLeft.begin() + iInner, o.baseLeft.end());
  for (int k = 0; k <= layers; ++k) o.fold.push_back(lattice.node(n, 0, k));
  o.apex = n;
  return o;
}

void addCurveAndPointRegions(const Outline& o, TetMesh& mesh) {
  auto curve = [](std::string name, const std::vector<int>& nodes) {
    Region r = makeRegion(std::move(name), RegionKind::Curve);
    for (size_t q = 0; q + 1 < nodes.size(); ++q) r.edges.push_back({nodes[q], nodes[q + 1]});
    return r;
  };
  mesh.addRegion(curve("axis", o.axis));
  mesh.addRegion(curve("sutureRight", o.sutureRight));
  mesh.addRegion(curve("sutureLeft", o.sutureLeft));
  mesh.addRegion(curve("baseLineRight", o.baseRight));
  mesh.addRegion(curve("baseLineLeft", o.baseLeft));
  if (!o.rearRight.empty()) mesh.addRegion(curve("rearLineRight", o.rearRight));
  if (!o.rearLeft.empty()) mesh.addRegion(curve("rearLineLeft", o.rearLeft));
  mesh.addRegion(curve("fold", o.fold));
  Region apex = makeRegion("apex", RegionKind::Points);
  apex.nodes = {o.apex};
  mesh.addRegion(apex);
}

void describePlan(const BreastShape& s, const Meridian& mer, const LayerPlan& plan, const TetMesh& mesh,
                  BreastMeshInfo& info) {
  const int n = plan.n;
  info.meridianSubdivisions = info.meridianSubdivisionsLeft = n;
  info.angularLayers = info.angularLayersRight = info.angularLayersLeft = plan.layers;
  info.rearLayersLeft = plan.mL;
  info.rearLayersRight = plan.mR;
  info.rearLeftDeg = plan.mL > 0 ? s.rearLeftDeg : 0;
  info.rearRightDeg = plan.mR > 0 ? s.rearRightDeg : 0;
  info.rearInnerRadius = !s.hasRearCut()   ? 0
                         : mer.grading > 1 ? mer.gradedBase(double(plan.iInner) / n) * mer.a
                                           : plan.iInner * mer.a / n;
  info.axisLayers = plan.layers / plan.width[1];
  info.coarseColumns =
      static_cast<int>(std::count_if(plan.level.begin() + 1, plan.level.end(), [](int m) { return m > 0; }));
  info.quality = mesh.quality();
}

// ---------------------------------------------------------------------------------------
// Two resolutions (meridianSubdivisionsLeft != meridianSubdivisions). Each half of the kept
// range is generated by the stages above as a shape of its own (its own automatic layers,
// coarsening at the axis and rear sector), and the halves meet in one transition layer
// centred on the middle of the range, between the coarser half's last section and the
// finer half's first: each triangle of the coarser section faces the 4 triangles it splits
// into in the finer one. That cell is split into tetrahedra from a node at its centroid;
// every face of the cell is triangulated by a rule that depends on the face alone (a side
// quadrilateral with its finer edge's midpoint: three triangles through that midpoint), so
// neighbouring cells agree. The axis carries the finer half's nodes throughout: the coarser
// half's tetrahedra on an axis edge are split at its midpoint.
// ---------------------------------------------------------------------------------------

struct Half {
  BreastShape shape;
  LayerPlan plan;
  std::optional<Lattice> lattice;
  TetMesh mesh;
  NodeTags tags;
  int scale = 1;        // lattice units of the finer half per unit of this one
  int offset = 0;       // global number of this half's first off-axis node
  int layerOffset = 0;  // global number of this half's layer boundary 0
  int n() const { return plan.n; }
  bool onAxis(int local) const { return local <= plan.n; }
  int global(int local) const { return onAxis(local) ? local * scale : offset + local - (plan.n + 1); }
  int node(int i, int j, int k) const { return global(lattice->node(i, j, k)); }
};

void buildHalf(Half& h) {
  const Meridian mer(h.shape);
  h.plan = planLayers(h.shape, mer);
  h.lattice.emplace(h.plan);
  const std::vector<Vec2> offsets = latticeOffsets(h.shape, *h.lattice);
  h.tags = placeNodes(mer, h.plan, *h.lattice, offsets, h.mesh);
  TetBuilder(h.plan, *h.lattice, h.tags, h.mesh).build();
}

double signedVolume(const TetMesh& m, int a, int b, int c, int d) {
  Mat3 D;
  D.col(0) = m.points.col(b) - m.points.col(a);
  D.col(1) = m.points.col(c) - m.points.col(a);
  D.col(2) = m.points.col(d) - m.points.col(a);
  return D.determinant();
}

// The tetrahedra from centroid node g to the closed surface `tris` around it. Throws when
// the cell is not star-shaped from g: the triangles oriented to face away from g must then
// disagree along some edge.
void addStar(int g, std::vector<std::array<int, 3>> tris, TetMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (auto& t : tris) {
    if (signedVolume(mesh, g, t[0], t[1], t[2]) < 0) std::swap(t[1], t[2]);
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed)
    if (count != 1 || directed.count({edge.second, edge.first}) == 0 ||
        directed.at({edge.second, edge.first}) != 1)
      throw std::logic_error("generateBreastMesh: a transition cell is not star-shaped from its centroid");
  for (const auto& t : tris) mesh.tets.push_back({g, t[0], t[1], t[2]});
}

TetMesh generateTwoResolutions(const BreastShape& s, BreastMeshInfo* info) {
  const double deg = BreastShape::degree, theta = s.keptAngle();
  const double middle = s.alphaRightDeg * deg + theta / 2;
  const int nR = s.meridianSubdivisions, nL = s.leftSubdivisions(), nF = std::max(nR, nL);
  // The transition layer is as wide as two automatic layers of the coarser half (one gave
  // cells next to the axis flatter than 3 degrees once the rim layers matched the meridian).
  BreastShape coarse = s;
  coarse.meridianSubdivisions = std::min(nR, nL);
  coarse.meridianSubdivisionsLeft = 0;
  const double width = 2 * theta / automaticAngularLayers(coarse);

  // Each half: half the automatic layers of the whole range at its resolution (so that they
  // keep its merging at the axis), over half the range less half the transition layer.
  auto halfLayers = [&](int n) {
    BreastShape whole = s;
    whole.meridianSubdivisions = n;
    whole.meridianSubdivisionsLeft = 0;
    return std::max(2, automaticAngularLayers(whole) / 2);
  };
  Half right, left;
  right.shape = left.shape = s;
  for (Half* h : {&right, &left}) h->shape.meridianSubdivisionsLeft = 0;
  right.shape.angularLayers = halfLayers(nR);
  left.shape.angularLayers = halfLayers(nL);
  right.shape.meridianSubdivisions = nR;
  right.shape.alphaLeftDeg = 360 - (middle - width / 2) / deg;
  right.shape.rearLeftDeg = 0;
  left.shape.meridianSubdivisions = nL;
  left.shape.alphaRightDeg = (middle + width / 2) / deg;
  left.shape.rearRightDeg = 0;
  buildHalf(right);
  buildHalf(left);
  right.scale = nF / nR;
  left.scale = nF / nL;
  const Half& c = nR < nL ? right : left;  // the coarser half
  const Half& f = nR < nL ? left : right;
  const int kC = &c == &right ? c.plan.layers : 0, kF = &f == &right ? f.plan.layers : 0;

  // Nodes: the finer axis, the halves' off-axis nodes, one centroid per transition cell.
  right.offset = nF + 1;
  left.offset = right.offset + right.mesh.nodeCount() - (nR + 1);
  left.layerOffset = right.plan.layers + 1;
  const int layers = left.layerOffset + left.plan.layers, cells = c.n() * c.n();
  const int halvesEnd = left.offset + left.mesh.nodeCount() - (nL + 1), nodeCount = halvesEnd + cells;
  TetMesh mesh;
  mesh.points.resize(3, nodeCount);
  NodeTags tags;
  tags.layer.assign(nodeCount, -1);
  tags.i.assign(nodeCount, -1);
  tags.j.assign(nodeCount, -1);
  for (int j = 0; j <= nF; ++j) {
    mesh.points.col(j) = f.mesh.points.col(j);
    tags.i[j] = 0;
    tags.j[j] = j;
  }
  for (const Half* h : {&right, &left})
    for (int g = h->n() + 1; g < h->mesh.nodeCount(); ++g) {
      const int q = h->global(g);
      mesh.points.col(q) = h->mesh.points.col(g);
      tags.layer[q] = h->tags.layer[g] + h->layerOffset;
      tags.i[q] = h->tags.i[g] * h->scale;
      tags.j[q] = h->tags.j[g] * h->scale;
    }

  // The halves' tetrahedra; the coarser half's on an axis edge split at its midpoint.
  for (const Half* h : {&right, &left})
    for (const auto& t : h->mesh.tets) {
      std::array<int, 4> g;
      int a = -1, b = -1;
      for (int v = 0; v < 4; ++v) {
        g[v] = h->global(t[v]);
        if (h->scale > 1 && h->onAxis(t[v])) (a < 0 ? a : b) = v;
      }
      if (b < 0) {
        mesh.tets.push_back(g);
        continue;
      }
      const int m = (g[a] + g[b]) / 2;
      std::array<int, 4> lower = g, upper = g;
      lower[b] = m;
      upper[a] = m;
      mesh.tets.push_back(lower);
      mesh.tets.push_back(upper);
    }

  // The transition cells.
  using P = std::array<int, 2>;
  auto cNode = [&](P p) { return c.node(p[0], p[1], kC); };
  auto fNode = [&](P p) { return f.node(p[0], p[1], kF); };
  auto twice = [](P p) { return P{2 * p[0], 2 * p[1]}; };
  auto sum = [](P p, P q) { return P{p[0] + q[0], p[1] + q[1]}; };
  int centroid = halvesEnd;
  auto cell = [&](const std::array<P, 3>& corner) {
    std::vector<std::array<int, 3>> tris;
    // The coarser face, split at an axis edge's midpoint as the coarser half's tetrahedra are.
    int axisEdge = -1;
    for (int e = 0; e < 3; ++e)
      if (corner[e][0] == 0 && corner[(e + 1) % 3][0] == 0) axisEdge = e;
    if (axisEdge < 0)
      tris.push_back({cNode(corner[0]), cNode(corner[1]), cNode(corner[2])});
    else {
      const P &x = corner[axisEdge], &y = corner[(axisEdge + 1) % 3], &z = corner[(axisEdge + 2) % 3];
      const int m = fNode(sum(x, y));
      tris.push_back({cNode(x), m, cNode(z)});
      tris.push_back({m, cNode(y), cNode(z)});
    }
    // The finer face: the 4 triangles of the split.
    const P A = twice(corner[0]), B = twice(corner[1]), C = twice(corner[2]);
    const P AB = sum(corner[0], corner[1]), BC = sum(corner[1], corner[2]), CA = sum(corner[2], corner[0]);
    for (const auto& t : {std::array<P, 3>{A, AB, CA}, {AB, B, BC}, {CA, BC, C}, {AB, BC, CA}})
      tris.push_back({fNode(t[0]), fNode(t[1]), fNode(t[2])});
    // The sides: through the finer edge's midpoint (an axis edge has no side).
    for (int e = 0; e < 3; ++e) {
      const P &x = corner[e], &y = corner[(e + 1) % 3];
      if (x[0] == 0 && y[0] == 0) continue;
      const int m = fNode(sum(x, y));
      for (const auto& t : {std::array<int, 3>{cNode(x), cNode(y), m},
                            {cNode(x), m, fNode(twice(x))},
                            {cNode(y), fNode(twice(y)), m}})
        if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) tris.push_back(t);
    }
    std::set<int> nodes;
    for (const auto& t : tris) nodes.insert(t.begin(), t.end());
    Vec3 centre = Vec3::Zero();
    for (int q : nodes) centre += mesh.points.col(q);
    mesh.points.col(centroid) = centre / double(nodes.size());
    tags.layer[centroid] = right.plan.layers;
    addStar(centroid++, std::move(tris), mesh);
  };
  const int n = c.n();
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      cell({P{i, j}, P{i + 1, j}, P{i, j + 1}});
      if (i + j + 2 <= n) cell({P{i + 1, j}, P{i + 1, j + 1}, P{i, j + 1}});
    }

  LayerPlan whole;
  whole.n = nF;
  whole.layers = layers;
  whole.mR = right.plan.mR;
  whole.mL = left.plan.mL;
  whole.iInner = right.plan.iInner * right.scale;
  whole.iInnerLeft = left.plan.iInner * left.scale;
  addVolumeAndSurfaceRegions(whole, tags, mesh);

  Outline o;
  for (int j = nF; j >= 0; --j) o.axis.push_back(j);
  for (int i = 0; i <= nR; ++i) {
    o.sutureRight.push_back(right.node(i, nR - i, 0));
    o.baseRight.push_back(right.node(i, 0, 0));
  }
  for (int i = 0; i <= nL; ++i) {
    o.sutureLeft.push_back(left.node(i, nL - i, left.plan.layers));
    o.baseLeft.push_back(left.node(i, 0, left.plan.layers));
  }
  if (right.plan.mR > 0) o.rearRight.assign(o.baseRight.begin() + right.plan.iInner, o.baseRight.end());
  if (left.plan.mL > 0) o.rearLeft.assign(o.baseLeft.begin() + left.plan.iInner, o.baseLeft.end());
  for (int k = 0; k <= right.plan.layers; ++k) o.fold.push_back(right.node(nR, 0, k));
  for (int k = 0; k <= left.plan.layers; ++k) o.fold.push_back(left.node(nL, 0, k));
  o.apex = nF;
  addCurveAndPointRegions(o, mesh);
  mesh.validate();

  if (info) {
    const Meridian mer(s);
    info->meridianSubdivisions = nR;
    info->meridianSubdivisionsLeft = nL;
    info->angularLayers = layers;
    info->angularLayersRight = right.plan.layers;
    info->angularLayersLeft = left.plan.layers;
    info->axisLayers = right.plan.layers / right.plan.width[1] + 1 + left.plan.layers / left.plan.width[1];
    info->coarseColumns = 0;
    for (const Half* h : {&right, &left})
      info->coarseColumns += static_cast<int>(
          std::count_if(h->plan.level.begin() + 1, h->plan.level.end(), [](int m) { return m > 0; }));
    info->rearLayersLeft = left.plan.mL;
    info->rearLayersRight = right.plan.mR;
    info->rearLeftDeg = left.plan.mL > 0 ? s.rearLeftDeg : 0;
    info->rearRightDeg = right.plan.mR > 0 ? s.rearRightDeg : 0;
    const Half& rear = right.plan.mR > 0 ? right : left;
    info->rearInnerRadius = s.hasRearCut() ? rear.plan.iInner * mer.a / rear.n() : 0;
    info->quality = mesh.quality();
  }
  return mesh;
}

}  // namespace

TetMesh generateBreastMesh(const BreastShape& s, BreastMeshInfo* info) {
  if (auto problems = shapeProblems(s); !problems.empty())
    throw std::invalid_argument("breast shape: " + problems.front().first + " " + problems.front().second);
  if (s.twoResolutions()) return generateTwoResolutions(s, info);
  const Meridian mer(s);
  const LayerPlan plan = planLayers(s, mer);
  const Lattice lattice(plan);
  const std::vector<Vec2> offsets = latticeOffsets(s, lattice);
  TetMesh mesh;
  const NodeTags tags = placeNodes(mer, plan, lattice, offsets, mesh);
  TetBuilder(plan, lattice, tags, mesh).build();
  addVolumeAndSurfaceRegions(plan, tags, mesh);
  addCurveAndPointRegions(latticeOutline(plan, lattice), mesh);
  mesh.validate();
  if (info) describePlan(s, mer, plan, mesh, *info);
  return mesh;
}

}  // namespace sutura::breast
