// SkinMembraneTerm: exact derivatives, the flat sheet and the sphere against closed form,
// rotation invariance, infeasible (collapsed) triangles and the plane-stress conversion.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "components/forcefields/SkinMembrane.h"
#include "framework/base/Error.h"
#include "tests/unit/forcefields/ForceFieldTestSupport.h"

namespace sutura {
namespace {

using test::DenseMatrix;

// Skin from docs/materials.md: E = 56 kPa, h = 1.55 mm, ν = 0.5.
constexpr double kMu = 56e3 * 1.55e-3 / 3.0, kLambda = 2 * kMu;

double closedFormW(double mu, double lambda, double a, double b, double gamma = 0) {
  // F∥ = [[a, γ], [0, b]] in the sheet's frame: tr C = a² + b² + γ², det F∥ = a b.
  const double J = a * b;
  return 0.5 * mu * (a * a + b * b + gamma * gamma - 2 - 2 * std::log(J)) + 0.5 * lambda * (J - 1) * (J - 1);
}

// A flat sheet [0,Lx] x [0,Ly] in the plane z = 0 of n x m squares, two triangles each,
// in a mesh of points only (the membrane needs no tetrahedra).
TetMesh flatSheet(int n, int m, double lx, double ly, std::mt19937* jitter = nullptr) {
  TetMesh mesh;
  mesh.points.resize(3, (n + 1) * (m + 1));
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i) {
      Vec3 p(lx * i / n, ly * j / m, 0);
      if (jitter && i > 0 && i < n && j > 0 && j < m) p += Vec3(u(*jitter) * lx / n, u(*jitter) * ly / m, 0);
      mesh.points.col(i + (n + 1) * j) = p;
    }
  Region skin;
  skin.name = "skin";
  skin.kind = RegionKind::Surface;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = i + (n + 1) * j, b = a + 1, c = a + (n + 1), d = c + 1;
      skin.triangles.push_back({a, b, d});
      skin.triangles.push_back({a, d, c});
    }
  mesh.addRegion(skin);
  return mesh;
}

// Icosahedron subdivided `levels` times, on the sphere of radius r about the origin.
TetMesh sphere(int levels, double r) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : p) v = v.normalized() * r;
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back((0.5 * (p[a] + p[b])).normalized() * r);
      return mid[key] = static_cast<int>(p.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]), ca = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], ab, ca});
      g.push_back({tri[1], bc, ab});
      g.push_back({tri[2], ca, bc});
      g.push_back({ab, bc, ca});
    }
    f = g;
  }
  TetMesh mesh;
  mesh.points.resize(3, static_cast<int>(p.size()));
  for (size_t i = 0; i < p.size(); ++i) mesh.points.col(i) = p[i];
  Region skin;
  skin.name = "skin";
  skin.kind = RegionKind::Surface;
  skin.triangles = f;
  mesh.addRegion(skin);
  return mesh;
}

Vector mapped(const TetMesh& rest, const Mat3& F, const Vec3& t = Vec3::Zero()) {
  Vector x(3 * rest.nodeCount());
  for (int n = 0; n < rest.nodeCount(); ++n) x.segment<3>(3 * n) = F * rest.points.col(n) + t;
  return x;
}

TEST(SkinMembrane, PlaneStressConversion) {
  const LameParameters p = membraneLameFromYoungPoisson(56e3, 0.5, 1.55e-3);
  EXPECT_NEAR(p.mu, 56e3 * 1.55e-3 / 3.0, 1e-12);
  EXPECT_NEAR(p.lambda, 2 * p.mu, 1e-12);
  EXPECT_NEAR(p.mu, 28.933, 1e-3);
  const LameParameters q = membraneLameFromYoungPoisson(1.0, 0.25, 2.0);
  EXPECT_NEAR(q.mu, 2.0 / 2.5, 1e-15);
  EXPECT_NEAR(q.lambda, 2.0 * 0.25 / (1 - 0.0625), 1e-15);
}

TEST(SkinMembrane, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(5);
  const TetMesh mesh = flatSheet(3, 2, 0.04, 0.03, &rng);
  for (double lambda : {kLambda, 0.0}) {
    const SkinMembraneTerm term(mesh, mesh.regions.at("skin").triangles, kMu, lambda);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 3; ++trial) {
      Mat3 F = Mat3::Identity();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) F(i, j) += 0.3 * u(rng);
      Vector x = mapped(mesh, test::randomRotation(rng) * F);
      for (int i = 0; i < x.size(); ++i) x[i] += 0.002 * u(rng);  // and out of plane: a curved skin
      for (int e = 0; e < term.elementCount(); ++e) {
        const Vector xe = test::elementPositions(term, e, x);
        ASSERT_GT(term.elementJacobian(e, xe.data()), 0.2);
        const auto err = test::checkElementDerivatives(term, e, xe, 1e-8);
        EXPECT_LT(err.gradient, 1e-6) << "element " << e;
        EXPECT_LT(err.hessian, 1e-5) << "element " << e;
        EXPECT_EQ(err.asymmetry, 0.0);
      }
    }
  }
}

TEST(SkinMembrane, FlatSheetHomogeneousStretchAndShearClosedForm) {
  std::mt19937 rng(8);
  const double lx = 0.05, ly = 0.04;
  const TetMesh mesh = flatSheet(4, 3, lx, ly, &rng);
  const SkinMembraneTerm term(mesh, mesh.regions.at("skin").triangles, kMu, kLambda);
  const struct {
    double a, b, g;
  } cases[] = {{1.2, 1.0, 0}, {0.8, 1.3, 0}, {1.1, 1.1, 0}, {1.0, 1.0, 0.4}, {1.15, 0.9, 0.2}};
  for (const auto& c : cases) {
    Mat3 F = Mat3::Identity();
    F(0, 0) = c.a;
    F(1, 1) = c.b;
    F(0, 1) = c.g;
    // Any rigid placement of the deformed sheet in space gives the same energy.
    const Mat3 R = test::randomRotation(rng);
    const auto r = test::assemble(term, mapped(mesh, R * F, Vec3(0.1, -0.2, 0.3)), false);
    ASSERT_TRUE(r.feasible);
    const double expected = lx * ly * closedFormW(kMu, kLambda, c.a, c.b, c.g);
    EXPECT_NEAR(r.value, expected, 1e-12 * std::max(expected, 1e-6)) << c.a << " " << c.b << " " << c.g;
  }
  // Stress-free at rest: zero energy and zero force.
  const auto rest = test::assemble(term, test::flatten(mesh.points), false);
  EXPECT_NEAR(rest.value, 0.0, 1e-18);
  EXPECT_LT(rest.gradient.cwiseAbs().maxCoeff(), 1e-13 * kMu * lx);
}

TEST(SkinMembrane, UniaxialMembraneTensionClosedForm) {
  // F∥ = diag(s, 1): the in-plane Piola tension along x is ∂W/∂s = μ(s − 1/s) + λ(s − 1),
  // the line force on the face x = L is that tension times the face length.
  const double lx = 0.03, ly = 0.02;
  const TetMesh mesh = flatSheet(3, 2, lx, ly);
  const SkinMembraneTerm term(mesh, mesh.regions.at("skin").triangles, kMu, kLambda);
  for (double s : {0.9, 1.25}) {
    const auto r = test::assemble(term, mapped(mesh, Vec3(s, 1, 1).asDiagonal()), false);
    double force = 0;
    for (int n = 0; n < mesh.nodeCount(); ++n)
      if (mesh.points(0, n) > lx - 1e-12) force += r.gradient[3 * n];
    const double tension = kMu * (s - 1 / s) + kLambda * (s - 1);
    EXPECT_NEAR(force, tension * ly, 1e-10 * std::abs(tension * ly)) << "s = " << s;
  }
}

TEST(SkinMembrane, SphereInflationClosedForm) {
  // Scaling a triangulated sphere by s about its centre stretches every triangle
  // isotropically by s: C = s² I, W = μ(s² − 1 − 2 ln s) + λ/2 (s² − 1)², exactly, for
  // any triangulation; the radial force Σ g·X is A0 dW/ds.
  const double R = 0.08;
  const TetMesh mesh = sphere(2, R);
  const SkinMembraneTerm term(mesh, mesh.regions.at("skin").triangles, kMu, kLambda);
  double area = 0;
  for (int e = 0; e < term.elementCount(); ++e) area += term.restArea(e);
  EXPECT_NEAR(area, 4 * M_PI * R * R, 0.02 * 4 * M_PI * R * R);  // the polyhedron is close to the sphere
  for (double s : {0.9, 1.1, 1.5}) {
    const auto r = test::assemble(term, mapped(mesh, s * Mat3::Identity(), Vec3(0.01, 0.02, -0.03)), false);
    ASSERT_TRUE(r.feasible);
    const double W = kMu * (s * s - 1 - 2 * std::log(s)) + 0.5 * kLambda * (s * s - 1) * (s * s - 1);
    EXPECT_NEAR(r.value, area * W, 1e-12 * area * W) << "s = " << s;
    double radial = 0;
    for (int n = 0; n < mesh.nodeCount(); ++n) radial += r.gradient.segment<3>(3 * n).dot(mesh.points.col(n));
    const double dW = kMu * (2 * s - 2 / s) + 2 * kLambda * (s * s - 1) * s;
    EXPECT_NEAR(radial, area * dW, 1e-10 * std::abs(area * dW)) << "s = " << s;
    // By symmetry, each node's force is radial (the mesh is symmetric under the icosahedral
    // group, but its nodes are not all alike: check the net force and torque instead).
    Vec3 net = Vec3::Zero();
    for (int n = 0; n < mesh.nodeCount(); ++n) net += r.gradient.segment<3>(3 * n);
    EXPECT_LT(net.norm(), 1e-12 * std::abs(area * dW / R));
  }
}

TEST(SkinMembrane, InvariantUnderRigidMotion) {
  std::mt19937 rng(13);
  const TetMesh mesh = sphere(1, 0.05);
  const SkinMembraneTerm term(mesh, mesh.regions.at("skin").triangles, kMu, kLambda);
  std::uniform_real_distribution<double> u(-1, 1);
  Vector x = mapped(mesh, Mat3::Identity() * 1.1);
  for (int i = 0; i < x.size(); ++i) x[i] += 0.003 * u(rng);
  for (int trial = 0; trial < 3; ++trial) {
    const Mat3 R = test::randomRotation(rng);
    const Vector y = test::transformed(x, R, Vec3(1.0, -2.0, 0.5));
    const DenseMatrix Q = test::blockRotation(R, 3);
    for (int e = 0; e < term.elementCount(); e += 7) {
      const Vector xe = test::elementPositions(term, e, x), ye = test::elementPositions(term, e, y);
      double v = 0, w = 0;
      Vector g(9), gr(9);
      DenseMatrix H(9, 9), Hr(9, 9);
      ASSERT_TRUE(term.evaluateElement(e, xe.data(), v, g.data(), H.data()));
      ASSERT_TRUE(term.evaluateElement(e, ye.data(), w, gr.data(), Hr.data()));
      EXPECT_NEAR(w, v, 1e-10 * std::abs(v));
      EXPECT_LT((gr - Q * g).norm(), 1e-9 * g.norm());
      EXPECT_LT((Hr - Q * H * Q.transpose()).norm(), 1e-9 * H.norm());
    }
  }
}

TEST(SkinMembrane, CollapsedTriangleIsInfeasibleWithoutNaN) {
  const TetMesh mesh = flatSheet(1, 1, 1, 1);
  const SkinMembraneTerm term(mesh, mesh.regions.at("skin").triangles, kMu, kLambda);
  Vector xe = test::elementPositions(term, 0, test::flatten(mesh.points));
  double v = 3.0;
  Vector g(9);
  DenseMatrix H(9, 9);
  Vector line = xe;
  line.segment<3>(6) = 0.5 * (xe.segment<3>(0) + xe.segment<3>(3));  // third node on the first edge
  EXPECT_FALSE(term.evaluateElement(0, line.data(), v, g.data(), H.data()));
  EXPECT_FALSE(std::isnan(v));
  Vector bad = xe;
  bad[2] = NAN;
  EXPECT_FALSE(term.evaluateElement(0, bad.data(), v, g.data(), H.data()));
  // A flipped triangle (mirror image) is not infeasible for a membrane: it has no inside.
  Vector flipped = xe;
  for (int a = 0; a < 3; ++a) flipped[3 * a + 1] = -flipped[3 * a + 1];
  EXPECT_TRUE(term.evaluateElement(0, flipped.data(), v, g.data(), H.data()));
  EXPECT_NEAR(v, 0.0, 1e-14);
  EXPECT_TRUE(std::isinf(SkinMembraneTerm::density(kMu, kLambda, Mat2::Zero().eval().data())));
}

}  // namespace
}  // namespace sutura
