#include "components/breast/BreastMeshGenerator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "framework/mechanics/mesh/SurfaceExtraction.h"

namespace sutura::breast {
namespace {

constexpr double kPi = std::numbers::pi;

// The meridian half-section as a curvilinear triangle O (axis foot) - B (rim) - A (apex),
// sides O-B on the trunk plane, O-A on the axis, B-A on the sphere. A lattice point with
// barycentric weights (λB, λA) maps to the straight triangle plus the bulge of the arc,
// blended linearly (exact on all three sides).
struct Meridian {
  double R, d, a, h, psiB;
  explicit Meridian(const BreastShape& s)
      : R(s.radius),
        d(s.truncation),
        a(s.baseRadius()),
        h(s.apexHeight()),
        psiB(std::asin(s.truncation / s.radius)) {}
  double arcLength() const { return R * (kPi / 2 - psiB); }
  // (ρ, y) of the lattice point.
  Vec2 map(double lB, double lA) const {
    Vec2 p(lB * a, lA * h);
    const double s = lB + lA;
    if (s > 1e-14) {
      const double t = lA / s;  // 0 at the rim B, 1 at the apex A, uniform in arc length
      const double psi = psiB + t * (kPi / 2 - psiB);
      const Vec2 arc(R * std::cos(psi), -d + R * std::sin(psi));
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
  std::vector<int> level(n + 1, 0);
  for (int i = 1; i < n; ++i) {
    const double rho = i * s.baseRadius() / n;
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
  const int wanted =
      std::max(3, static_cast<int>(std::lround(s.keptAngle() * 0.5 * m.a / meridianSpacing(s))));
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

TetMesh generateBreastMesh(const BreastShape& s, BreastMeshInfo* info) {
  if (auto problems = shapeProblems(s); !problems.empty())
    throw std::invalid_argument("breast shape: " + problems.front().first + " " + problems.front().second);
  const Meridian mer(s);
  const int n = s.meridianSubdivisions;
  const int layers = s.angularLayers > 0 ? s.angularLayers : automaticAngularLayers(s);
  const double theta = s.keptAngle();
  const double phiStart = s.alphaRightDeg * BreastShape::degree;
  const int iInner =
      std::clamp(static_cast<int>(std::ceil(s.rearInnerRadius / (mer.a / n) - 1e-9)), 0, n - 1);

  // Coarsening levels per column, limited by what the layer count allows.
  std::vector<int> level = wantedLevels(s, layers);
  const int maxLevel = std::max(0, twos(layers) - symmetryTwos(s));
  for (int& m : level) m = std::min(m, maxLevel);

  // φ of each layer boundary: uniform, except that the rear sectors' edges fall on layers.
  // Where the rear slit runs (columns i >= iInner) they must be boundaries of the coarse
  // layers too: the rear layer counts are made multiples of 2^c for the largest c that keeps
  // the rear layers within [2/3, 3/2] of the nominal width, and those columns coarsened to c.
  const double nominal = theta / layers;
  const double betaR = s.rearRightDeg * BreastShape::degree, betaL = s.rearLeftDeg * BreastShape::degree;
  int mR = 0, mL = 0;
  if (s.hasRearCut()) {
    auto rearLayers = [&](double beta, int unit) {
      return beta > 0 ? unit * std::max(1, static_cast<int>(std::lround(beta / (nominal * unit)))) : 0;
    };
    auto fits = [&](double beta, int count) {
      return count == 0 || (beta / count >= nominal * 2 / 3 && beta / count <= nominal * 1.5);
    };
    int c = level[std::max(iInner, 1)];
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
    for (int i = iInner; i <= n; ++i) level[i] = std::min(level[i], c);
  }
  if ((betaR > 0 && mR == 0) || (betaL > 0 && mL == 0))
    throw std::invalid_argument("too few angular layers (" + std::to_string(layers) +
                                ") for two rear sectors and the back between them; give more angularLayers");
  // Neighbouring columns differ by one level at most (2:1 interfaces).
  for (int i = n - 1; i >= 1; --i) level[i] = std::min(level[i], level[i + 1] + 1);
  std::vector<int> width(n + 1);  // of column i's layers, in fine layers
  for (int i = 0; i <= n; ++i) width[i] = 1 << level[i];

  std::vector<double> phi(layers + 1);
  const int mid = layers - mR - mL;
  for (int k = 0; k <= layers; ++k) {
    if (k <= mR && mR > 0)
      phi[k] = phiStart + betaR * k / mR;
    else if (k >= layers - mL && mL > 0)
      phi[k] = phiStart + theta - betaL * (layers - k) / mL;
    else
      phi[k] = phiStart + betaR + (theta - betaR - betaL) * (k - mR) / mid;
  }

  // Lattice nodes (i, j), i + j <= n: i along the base O->B, j along the axis O->A.
  // Axis nodes (i = 0) are shared by every layer; column i has nodes on the layer
  // boundaries k that are multiples of width[i]. Numbered layer by layer.
  std::vector<int> local((n + 1) * (n + 1), -1);
  auto lat = [&](int i, int j) -> int& { return local[i * (n + 1) + j]; };
  int perLayer = 0;
  for (int i = 1; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) lat(i, j) = perLayer++;
  const int axisCount = n + 1;
  std::vector<int> index((layers + 1) * perLayer, -1);
  int nodeCount = axisCount;
  for (int k = 0; k <= layers; ++k)
    for (int i = 1; i <= n; ++i)
      if (k % width[i] == 0)
        for (int j = 0; i + j <= n; ++j) index[k * perLayer + lat(i, j)] = nodeCount++;
  auto node = [&](int i, int j, int k) { return i == 0 ? j : index[k * perLayer + lat(i, j)]; };

  // Perturbation: a fixed random offset per lattice node in lattice coordinates, kept on
  // its boundary side, scaled by the layer fraction k/layers (0 at the right face, full at
  // the left face), so neighbouring layers differ little and the faces do not match.
  std::vector<Vec2> offset(perLayer, Vec2::Zero());
  if (s.perturbation > 0) {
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
        offset[lat(i, j)] = o * (s.perturbation / n);
      }
  }

  // The order that decides every diagonal: (|2k - layers|, lattice node, k), axis nodes first.
  // It is invariant under the mirror k -> layers - k up to the last key, which only decides
  // between a node and its mirror image: for a symmetric shape those never share an element
  // (layers/2 is a boundary of every column), so the tetrahedra are mirror images too.
  TetMesh mesh;
  mesh.points.resize(3, nodeCount);
  std::vector<int> nodeLayer(nodeCount, -1), nodeI(nodeCount, 0), nodeJ(nodeCount, 0);
  std::vector<std::int64_t> order(nodeCount);
  auto place = [&](int g, int i, int j, double lB, double lA, double ph) {
    const Vec2 m = mer.map(lB, lA);
    mesh.points.col(g) = Vec3(-m.x() * std::sin(ph), m.y(), -m.x() * std::cos(ph));
    nodeI[g] = i;
    nodeJ[g] = j;
  };
  for (int j = 0; j <= n; ++j) {
    place(j, 0, j, 0.0, double(j) / n, 0.0);
    order[j] = j - axisCount;
  }
  for (int k = 0; k <= layers; ++k)
    for (int i = 1; i <= n; ++i)
      if (k % width[i] == 0)
        for (int j = 0; i + j <= n; ++j) {
          const int g = node(i, j, k);
          const Vec2 o = offset[lat(i, j)] * (double(k) / layers);
          place(g, i, j, double(i) / n + o.x(), double(j) / n + o.y(), phi[k]);
          nodeLayer[g] = k;
          order[g] = (std::int64_t(std::abs(2 * k - layers)) * perLayer + lat(i, j)) * (layers + 1) + k;
        }
  // Exact positions where they matter: the rim on y = 0, the skin on the sphere.
  for (int k = 0; k <= layers; ++k) mesh.points(1, node(n, 0, k)) = 0.0;
  mesh.points.col(n) = Vec3(0, mer.h, 0);

  // Tetrahedra.
  auto before = [&](int a, int b) { return order[a] < order[b]; };
  auto first = [&](int a, int b) { return before(a, b) ? a : b; };
  auto addTet = [&](std::array<int, 4> t) {
    Mat3 D;
    for (int c = 0; c < 3; ++c) D.col(c) = mesh.points.col(t[c + 1]) - mesh.points.col(t[0]);
    if (D.determinant() < 0) std::swap(t[1], t[2]);
    mesh.tets.push_back(t);
  };
  // Pyramid over the quadrilateral a-b-c-d (cyclic), split along the diagonal through its
  // first node in the order: the same rule as the prisms', so shared quadrilaterals agree.
  auto pyramid = [&](int apex, int a, int b, int c, int d) {
    const int f = first(first(a, b), first(c, d));
    if (f == a || f == c) {
      addTet({apex, a, b, c});
      addTet({apex, a, c, d});
    } else {
      addTet({apex, a, b, d});
      addTet({apex, b, c, d});
    }
  };
  // Prism b-t into 3 tetrahedra (Dompierre et al. 1999): each quadrilateral's diagonal
  // through its first node.
  auto prism = [&](const std::array<int, 3>& b, const std::array<int, 3>& t) {
    std::array<int, 6> v{b[0], b[1], b[2], t[0], t[1], t[2]};
    const int at = static_cast<int>(std::min_element(v.begin(), v.end(), before) - v.begin());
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
  };
  // The lattice triangle swept over [φ_k, φ_k+w], w the widest layer of its columns.
  using Lattice = std::array<int, 2>;
  auto elementWidth = [&](const std::array<Lattice, 3>& tri) {
    int w = 0;
    for (const Lattice& p : tri)
      if (p[0] > 0) w = std::max(w, width[p[0]]);
    return w;
  };
  auto sweep = [&](std::array<Lattice, 3> tri, int k) {
    const int w = elementWidth(tri);
    auto at = [&](const Lattice& p, int dk) { return node(p[0], p[1], k + dk); };
    int onAxis = 0, coarse = 0;
    for (const Lattice& p : tri) {
      onAxis += p[0] == 0;
      coarse += p[0] > 0 && width[p[0]] == w;
    }
    if (onAxis > 0) {
      // Next to the axis (the other nodes in column 1): axis nodes first.
      while (tri[0][0] != 0 || (onAxis == 2 && tri[1][0] != 0))
        std::rotate(tri.begin(), tri.begin() + 1, tri.end());
      if (onAxis == 2) return addTet({at(tri[0], 0), at(tri[1], 0), at(tri[2], 0), at(tri[2], w)});
      return pyramid(at(tri[0], 0), at(tri[1], 0), at(tri[2], 0), at(tri[2], w), at(tri[1], w));
    }
    if (coarse == 3)
      return prism({at(tri[0], 0), at(tri[1], 0), at(tri[2], 0)},
                   {at(tri[0], w), at(tri[1], w), at(tri[2], w)});
    // A 2:1 interface: coarse nodes on k and k + w only, fine ones also on k + w/2.
    const int h = w / 2;
    if (coarse == 1) {
      while (width[tri[0][0]] != w) std::rotate(tri.begin(), tri.begin() + 1, tri.end());
      const Lattice &p = tri[0], &q = tri[1], &r = tri[2];
      pyramid(at(p, 0), at(q, 0), at(r, 0), at(r, h), at(q, h));
      pyramid(at(p, w), at(q, h), at(r, h), at(r, w), at(q, w));
      return addTet({at(p, 0), at(p, w), at(q, h), at(r, h)});
    }
    while (width[tri[2][0]] == w) std::rotate(tri.begin(), tri.begin() + 1, tri.end());
    const Lattice &p = tri[0], &pp = tri[1], &q = tri[2];
    addTet({at(p, 0), at(pp, 0), at(q, 0), at(q, h)});
    addTet({at(p, w), at(pp, w), at(q, h), at(q, w)});
    pyramid(at(q, h), at(p, 0), at(pp, 0), at(pp, w), at(p, w));
  };
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        const std::array<Lattice, 3> lower{{{i, j}, {i + 1, j}, {i, j + 1}}};
        if (k % elementWidth(lower) == 0) sweep(lower, k);
        if (i + j + 2 > n) continue;
        const std::array<Lattice, 3> upper{{{i + 1, j}, {i + 1, j + 1}, {i, j + 1}}};
        if (k % elementWidth(upper) == 0) sweep(upper, k);
      }

  // Surface regions from the outward boundary.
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
    bool base = true, sphere = true, right = true, left = true, inner = true;
    int kMin = layers, kMax = 0;
    for (int g : tri) {
      base &= nodeJ[g] == 0;
      sphere &= nodeI[g] + nodeJ[g] == n;
      right &= nodeLayer[g] <= 0;
      left &= nodeLayer[g] == -1 || nodeLayer[g] == layers;
      inner &= nodeI[g] >= iInner;
      if (nodeLayer[g] >= 0) kMin = std::min(kMin, nodeLayer[g]), kMax = std::max(kMax, nodeLayer[g]);
    }
    if (base) {
      chassaignac.triangles.push_back(tri);
      if (mR > 0 && inner && kMax <= mR)
        rearR.triangles.push_back(tri);
      else if (mL > 0 && inner && kMin >= layers - mL)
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

  // Curves, in chain order.
  auto curve = [](std::string name, const std::vector<int>& nodes) {
    Region r = makeRegion(std::move(name), RegionKind::Curve);
    for (size_t q = 0; q + 1 < nodes.size(); ++q) r.edges.push_back({nodes[q], nodes[q + 1]});
    return r;
  };
  std::vector<int> axisNodes, suR, suL, baseR, baseL, rimNodes;
  for (int j = n; j >= 0; --j) axisNodes.push_back(node(0, j, 0));
  for (int i = 0; i <= n; ++i) {
    suR.push_back(node(i, n - i, 0));
    suL.push_back(node(i, n - i, layers));
    baseR.push_back(node(i, 0, 0));
    baseL.push_back(node(i, 0, layers));
  }
  for (int k = 0; k <= layers; ++k) rimNodes.push_back(node(n, 0, k));

  for (Region* r : {&all, &skin, &back, &cutL, &cutR, &cuts, &chassaignac}) mesh.addRegion(std::move(*r));
  if (mL > 0) mesh.addRegion(std::move(rearL));
  if (mR > 0) mesh.addRegion(std::move(rearR));
  mesh.addRegion(curve("axis", axisNodes));
  mesh.addRegion(curve("sutureRight", suR));
  mesh.addRegion(curve("sutureLeft", suL));
  mesh.addRegion(curve("baseLineRight", baseR));
  mesh.addRegion(curve("baseLineLeft", baseL));
  if (mR > 0) mesh.addRegion(curve("rearLineRight", std::vector<int>(baseR.begin() + iInner, baseR.end())));
  if (mL > 0) mesh.addRegion(curve("rearLineLeft", std::vector<int>(baseL.begin() + iInner, baseL.end())));
  mesh.addRegion(curve("fold", rimNodes));
  Region apex = makeRegion("apex", RegionKind::Points);
  apex.nodes = {n};
  mesh.addRegion(apex);
  mesh.validate();

  if (info) {
    info->meridianSubdivisions = n;
    info->angularLayers = layers;
    info->rearLayersLeft = mL;
    info->rearLayersRight = mR;
    info->rearLeftDeg = mL > 0 ? s.rearLeftDeg : 0;
    info->rearRightDeg = mR > 0 ? s.rearRightDeg : 0;
    info->rearInnerRadius = s.hasRearCut() ? iInner * mer.a / n : 0;
    info->axisLayers = layers / width[1];
    info->coarseColumns =
        static_cast<int>(std::count_if(level.begin() + 1, level.end(), [](int m) { return m > 0; }));
    info->quality = mesh.quality();
  }
  return mesh;
}

}  // namespace sutura::breast
