// Signed distance to a triangulated surface (components/scan/SurfaceDistance.h): a faceted
// sphere gives |p| - R to within its facets' depth inside and outside, a bumpy non-convex
// closed surface the sign of ray parity near its edges and corners, a closed box its exact
// signed distance also where the nearest point is on an edge or a corner (where the nearest
// triangle's own normal would give 0 or the wrong sign), the tree's answer is the brute-force
// minimum over every triangle of a synthetic scan, and beyond an open rim the distance is to
// the rim, signed by the side of the last triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "components/scan/SurfaceDistance.h"
#include "components/scan/SurfaceRays.h"
#include "components/scan/SurfaceReader.h"
#include "components/scan/SurfaceTopology.h"
#include "tests/support/TestPaths.h"

namespace sutura::scan {
namespace {

struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// Unit icosphere subdivided `level` times, outward.
Mesh icosphere(int level) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  Mesh m;
  m.vertices = {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
                Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
                Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  for (Vec3& v : m.vertices) v.normalize();
  m.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto [it, inserted] = mid.try_emplace(key, static_cast<int>(m.vertices.size()));
      if (inserted) m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return it->second;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : m.triangles) {
      const int a = middle(f[0], f[1]), b = middle(f[1], f[2]), c = middle(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  return m;
}

TEST(SurfaceDistance, FacetedSphereGivesRadiusMinusDistanceInsideAndOutside) {
  const double R = 0.09;
  Mesh m = icosphere(4);
  for (Vec3& v : m.vertices) v *= R;
  // The facets lie inside the sphere by at most `depth` (the centre's least distance to a face).
  double depth = 0;
  for (const auto& f : m.triangles) {
    const Vec3 n =
        (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]).normalized();
    depth = std::max(depth, R - n.dot(m.vertices[f[0]]));
  }
  ASSERT_GT(depth, 0);
  ASSERT_LT(depth, 0.002 * R);
  const SurfaceDistance d(m.vertices, m.triangles);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(0.2 * R, 2 * R), unit(-1, 1);
  int inside = 0, outside = 0;
  for (int q = 0; q < 2000; ++q) {
    Vec3 u(unit(rng), unit(rng), unit(rng));
    if (u.norm() < 0.1) continue;
    const Vec3 p = radius(rng) * u.normalized();
    const auto n = d.nearest(p);
    const double exact = p.norm() - R;
    EXPECT_LE(std::abs(n.signedDistance - exact), depth + 1e-15) << "at " << p.transpose();
    EXPECT_GE(n.signedDistance, exact - 1e-15);  // the facets are inside the sphere
    EXPECT_FALSE(n.onBoundary);
    EXPECT_NEAR(n.distance, std::abs(n.signedDistance), 0);
    (exact < 0 ? inside : outside)++;
  }
  EXPECT_GT(inside, 400);
  EXPECT_GT(outside, 400);
}

// The unit cube [0, 1]³ as 12 outward triangles.
Mesh cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

double boxDistance(const Vec3& p) {
  const Vec3 q = (p - Vec3::Constant(0.5)).cwiseAbs() - Vec3::Constant(0.5);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

TEST(SurfaceDistance, ClosedBoxIsSignedRightNearEdgesAndCorners) {
  const Mesh m = cube();
  const SurfaceDistance d(m.vertices, m.triangles);
  // Nearest point on an edge or a corner, straight out of one face: the neighbouring face's
  // normal is orthogonal to p - nearest, so only the pseudo-normal tells the side.
  struct Case {
    Vec3 p;
    SurfaceDistance::Feature feature;
  };
  const Case cases[] = {
      {Vec3(1.25, 0.5, 1.0), SurfaceDistance::Feature::Edge},
      {Vec3(0.5, -0.25, 0.0), SurfaceDistance::Feature::Edge},
      {Vec3(1.3, 1.2, 0.5), SurfaceDistance::Feature::Edge},
      {Vec3(1.25, 1.0, 1.0), SurfaceDistance::Feature::Vertex},
      {Vec3(-0.1, -0.2, -0.3), SurfaceDistance::Feature::Vertex},
      {Vec3(0, 0, 1.5), SurfaceDistance::Feature::Vertex},
  };
  for (const Case& c : cases) {
    const auto n = d.nearest(c.p);
    EXPECT_EQ(n.feature, c.feature) << c.p.transpose();
    EXPECT_GT(n.signedDistance, 0) << c.p.transpose();
    EXPECT_NEAR(n.signedDistance, boxDistance(c.p), 1e-15) << c.p.transpose();
    EXPECT_FALSE(n.onBoundary);
  }
  // A grid through and around the box (many points equidistant to two or three faces).
  int inside = 0;
  for (int i = -3; i <= 13; ++i)
    for (int j = -3; j <= 13; ++j)
      for (int k = -3; k <= 13; ++k) {
        const Vec3 p(0.1 * i, 0.1 * j + 0.003, 0.1 * k);
        const double exact = boxDistance(p);
        const auto n = d.nearest(p);
        if (exact == 0) continue;  // on the surface: either sign
        EXPECT_NEAR(n.signedDistance, exact, 1e-12) << p.transpose();
        inside += exact < 0;
      }
  EXPECT_GT(inside, 500);
}

// A closed, bumpy, non-convex surface (a sphere's vertices moved in and out along their
// radii): near its concave and convex edges and corners, the sign agrees with inside/outside
// by the parity of a ray's crossings. The nearest triangle's own normal gets some of these
// wrong (where the nearest point is a concave corner), the pseudo-normal none.
TEST(SurfaceDistance, SignAgreesWithRayParityOnANonConvexSurface) {
  Mesh m = icosphere(2);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (Vec3& v : m.vertices) v *= 0.7 + 0.6 * u(rng);
  const SurfaceDistance d(m.vertices, m.triangles);
  const SurfaceRays rays(m.vertices, m.triangles);
  const Vec3 direction = Vec3(0.3141, 0.5926, 0.5358).normalized();
  int checked = 0, corners = 0;
  for (size_t v = 0; v < m.vertices.size(); ++v)
    for (int k = 0; k < 20; ++k) {
      const Vec3 offset = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.08;
      const Vec3 p = m.vertices[v] + offset;
      const auto hits = rays.hits(p, direction, 1e-12);
      const bool inside = hits.size() % 2 == 1;
      const auto n = d.nearest(p);
      if (n.distance < 1e-9) continue;
      EXPECT_EQ(n.signedDistance < 0, inside) << p.transpose() << " nearest " << n.point.transpose();
      corners += n.feature != SurfaceDistance::Feature::Face;
      ++checked;
    }
  EXPECT_GT(checked, 3000);
  EXPECT_GT(corners, 500);  // many nearest points on an edge or a vertex
}

TEST(SurfaceDistance, TreeFindsTheBruteForceMinimumOnAScan) {
  TriangleSurface s = readSurface(test::dataPath("scans/ptotic.ply"));
  checkAndRepairSurface(s);
  const SurfaceDistance d(s.vertices, s.triangles);
  Vec3 lo = s.vertices[0], hi = lo;
  for (const Vec3& v : s.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vec3 margin = 0.3 * (hi - lo);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int onBoundary = 0;
  for (int q = 0; q < 400; ++q) {
    const Vec3 p = lo - margin + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo + 2 * margin);
    // And as many right next to the skin, where the sign matters most.
    const Vec3 nearSkin =
        s.vertices[q * 7 % s.vertices.size()] + 0.2 * Vec3(u(rng) - .5, u(rng) - .5, u(rng) - .5);
    for (const Vec3& x : {p, nearSkin}) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& t : s.triangles)
        best = std::min(
            best,
            closestPointOnTriangle(x, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]).squaredDistance);
      const auto n = d.nearest(x);
      EXPECT_EQ(n.distance, std::sqrt(best)) << x.transpose();
      EXPECT_EQ((x - n.point).squaredNorm(), best);
      onBoundary += n.onBoundary;
    }
  }
  EXPECT_GT(onBoundary, 20);  // the points beyond the ragged rim
}

// An open sheet z = 0 over [0, 2] x [0, 1] (normals +z): beyond its rim the distance is to
// the rim, signed by the sheet's side, and flagged.
TEST(SurfaceDistance, BeyondTheRimTheDistanceIsToTheRimSignedByTheSheetsSide) {
  const std::vector<Vec3> v = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0),
                               Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(2, 1, 0)};
  const std::vector<std::array<int, 3>> t = {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}};
  const SurfaceDistance d(v, t);
  const auto above = d.nearest(Vec3(2.3, 0.5, 0.4));
  EXPECT_TRUE(above.onBoundary);
  EXPECT_EQ(above.feature, SurfaceDistance::Feature::Edge);
  EXPECT_NEAR(above.signedDistance, 0.5, 1e-15);  // to (2, 0.5, 0)
  const auto below = d.nearest(Vec3(2.3, 0.5, -0.4));
  EXPECT_NEAR(below.signedDistance, -0.5, 1e-15);
  const auto corner = d.nearest(Vec3(-0.3, -0.4, -1.2));
  EXPECT_TRUE(corner.onBoundary);
  EXPECT_EQ(corner.feature, SurfaceDistance::Feature::Vertex);
  EXPECT_NEAR(corner.signedDistance, -1.3, 1e-15);
  // In the sheet's plane beyond the rim: the tangent plane counts as outside.
  EXPECT_NEAR(d.nearest(Vec3(1, 1.5, 0)).signedDistance, 0.5, 1e-15);
  // Over the sheet's inner edge (1, y): not the boundary, the distance straight down.
  const auto inner = d.nearest(Vec3(1, 0.5, -0.2));
  EXPECT_FALSE(inner.onBoundary);
  EXPECT_NEAR(inner.signedDistance, -0.2, 1e-15);
}

}  // namespace
}  // namespace sutura::scan
