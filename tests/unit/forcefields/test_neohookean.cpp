// NeoHookeanTerm: exact derivatives, closed-form homogeneous deformations, objectivity,
// infeasible configurations, input validation, and the lane kernel's bits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "components/forcefields/NeoHookean.h"
#include "framework/base/Error.h"
#include "tests/unit/forcefields/ForceFieldTestSupport.h"

namespace sutura {
namespace {

using test::DenseMatrix;

// Breast tissue from docs/materials.md: E = 3 kPa, ν = 0.45.
constexpr double kMu = 1034.4827586206898, kLambda = 9310.3448275862102;

double closedFormW(const Mat3& F, double mu, double lambda) {
  const double J = F.determinant();
  return 0.5 * mu * ((F.transpose() * F).trace() - 3 - 2 * std::log(J)) + 0.5 * lambda * (J - 1) * (J - 1);
}

// Box with interior nodes moved randomly: tests must not rely on a regular mesh.
TetMesh jitteredBox(std::mt19937& rng) {
  TetMesh mesh = test::makeBox(2, 2, 2, 0.04, 0.05, 0.03);
  std::uniform_real_distribution<double> u(-0.004, 0.004);
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    const Vec3 p = mesh.points.col(n);
    const bool interior = p.x() > 1e-9 && p.x() < 0.04 - 1e-9 && p.y() > 1e-9 && p.y() < 0.05 - 1e-9 &&
                          p.z() > 1e-9 && p.z() < 0.03 - 1e-9;
    if (interior) mesh.points.col(n) += Vec3(u(rng), u(rng), u(rng));
  }
  return mesh;
}

Vector randomDeformation(const TetMesh& rest, std::mt19937& rng, double strain, double noise) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat3 F = Mat3::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) F(i, j) += strain * u(rng);
  Vector x(3 * rest.nodeCount());
  for (int n = 0; n < rest.nodeCount(); ++n)
    x.segment<3>(3 * n) = F * rest.points.col(n) + Vec3(u(rng), u(rng), u(rng)) * noise;
  return x;
}

Vector homogeneous(const TetMesh& rest, const Mat3& F) {
  Vector x(3 * rest.nodeCount());
  for (int n = 0; n < rest.nodeCount(); ++n) x.segment<3>(3 * n) = F * rest.points.col(n);
  return x;
}

TEST(NeoHookean, YoungPoissonConversionMatchesFormula) {
  const LameParameters p = lameFromYoungPoisson(3000.0, 0.45);
  EXPECT_NEAR(p.mu, 3000.0 / 2.9, 1e-12);
  EXPECT_NEAR(p.lambda, 3000.0 * 0.45 / (1.45 * 0.1), 1e-9);
  EXPECT_NEAR(p.mu, kMu, 1e-9);
  EXPECT_NEAR(p.lambda, kLambda, 1e-8);
  const LameParameters q = lameFromYoungPoisson(1.0, 0.0);
  EXPECT_DOUBLE_EQ(q.mu, 0.5);
  EXPECT_DOUBLE_EQ(q.lambda, 0.0);
}

TEST(NeoHookean, RegionSelectsItsTetrahedra) {
  TetMesh mesh = test::makeBox(2, 1, 1);
  Region half;
  half.name = "left";
  half.kind = RegionKind::Volume;
  for (int t = 0; t < 6; ++t) half.tets.push_back(t);
  mesh.regions["left"] = half;
  const NeoHookeanTerm term(mesh, 1.0, 1.0, mesh.regions.at("left").tets);
  ASSERT_EQ(term.elementCount(), 6);
  double volume = 0;
  for (int e = 0; e < 6; ++e) volume += term.restVolume(e);
  EXPECT_NEAR(volume, 0.5, 1e-14);
  EXPECT_EQ(NeoHookeanTerm(mesh, 1.0, 1.0).elementCount(), 12);
}

TEST(NeoHookean, RestStateIsStressFree) {
  std::mt19937 rng(1);
  const TetMesh mesh = jitteredBox(rng);
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  const auto a = test::assemble(term, test::flatten(mesh.points));
  ASSERT_TRUE(a.feasible);
  EXPECT_NEAR(a.value, 0.0, 1e-15);
  EXPECT_LT(a.gradient.cwiseAbs().maxCoeff(), 1e-12 * kLambda * 0.05 * 0.05);
  // Linear elasticity at rest: the Hessian is positive semi-definite with exactly the six
  // rigid modes in its kernel.
  Eigen::SelfAdjointEigenSolver<DenseMatrix> eig(a.hessian);
  const auto& ev = eig.eigenvalues();
  EXPECT_GT(ev[0], -1e-9 * ev[ev.size() - 1]);
  EXPECT_LT(std::abs(ev[5]), 1e-9 * ev[ev.size() - 1]);
  EXPECT_GT(ev[6], 1e-6 * ev[ev.size() - 1]);
}

TEST(NeoHookean, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 4; ++trial) {
    const TetMesh mesh = jitteredBox(rng);
    const double lambda = trial == 3 ? 0.0 : kLambda;
    const NeoHookeanTerm term(mesh, kMu, lambda);
    const Vector x = randomDeformation(mesh, rng, 0.25, 0.002);
    for (int e = 0; e < term.elementCount(); e += 5) {
      const Vector xe = test::elementPositions(term, e, x);
      ASSERT_GT(term.elementJacobian(e, xe.data()), 0.2);
      const auto err = test::checkElementDerivatives(term, e, xe, 1e-7);
      EXPECT_LT(err.gradient, 1e-7) << "element " << e;
      EXPECT_LT(err.hessian, 1e-6) << "element " << e;
      EXPECT_EQ(err.asymmetry, 0.0);
    }
  }
}

TEST(NeoHookean, GradientIsConsistentWithoutHessianAndValueAlone) {
  std::mt19937 rng(3);
  const TetMesh mesh = jitteredBox(rng);
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  const Vector x = randomDeformation(mesh, rng, 0.2, 0.002);
  const Vector xe = test::elementPositions(term, 4, x);
  double v1 = 0, v2 = 0, v3 = 0;
  Vector g1(12), g2(12);
  DenseMatrix h(12, 12);
  ASSERT_TRUE(term.evaluateElement(4, xe.data(), v1, nullptr, nullptr));
  ASSERT_TRUE(term.evaluateElement(4, xe.data(), v2, g1.data(), nullptr));
  ASSERT_TRUE(term.evaluateElement(4, xe.data(), v3, g2.data(), h.data()));
  EXPECT_EQ(v1, v2);
  EXPECT_EQ(v1, v3);
  EXPECT_EQ((g1 - g2).norm(), 0.0);
}

TEST(NeoHookean, UniaxialStretchClosedForm) {
  // F = diag(s, t, t) with t from the stress-free lateral condition P22 = 0:
  //   μ (t² − 1) + λ J (J − 1) = 0,  J = s t²  ->  λ s² u² + (μ − λ s) u − μ = 0,  u = t².
  const TetMesh mesh = test::makeBox(2, 2, 2, 0.03, 0.02, 0.025);
  const double volume = 0.03 * 0.02 * 0.025;
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  for (double s : {0.7, 1.1, 1.5}) {
    const double a = kLambda * s * s, b = kMu - kLambda * s, c = -kMu;
    const double u = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
    const double t = std::sqrt(u), J = s * u;
    const Mat3 F = Vec3(s, t, t).asDiagonal();
    const double W = 0.5 * kMu * (s * s + 2 * u - 3 - 2 * std::log(J)) + 0.5 * kLambda * (J - 1) * (J - 1);
    const double P11 = kMu * (s - 1 / s) + kLambda * (J - 1) * J / s;
    const auto r = test::assemble(term, homogeneous(mesh, F), false);
    ASSERT_TRUE(r.feasible);
    EXPECT_NEAR(r.value, volume * W, 1e-12 * volume * W) << "s = " << s;
    const Mat3 P = test::virialStress(r.gradient, mesh, volume);
    EXPECT_NEAR(P(0, 0), P11, 1e-10 * std::abs(P11)) << "s = " << s;
    EXPECT_NEAR(P(1, 1), 0.0, 1e-10 * std::abs(P11));
    EXPECT_NEAR(P(2, 2), 0.0, 1e-10 * std::abs(P11));
    EXPECT_LT((P - Mat3(P.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 1e-10 * std::abs(P11));
    // Single element: its own gradient gives the same stress.
    const Vector xe = test::elementPositions(term, 0, homogeneous(mesh, F));
    double v = 0;
    Vector g(12);
    ASSERT_TRUE(term.evaluateElement(0, xe.data(), v, g.data(), nullptr));
    Mat3 Pe = Mat3::Zero();
    for (int k = 0; k < 4; ++k)
      Pe += g.segment<3>(3 * k) * mesh.points.col(term.elementNodes(0)[k]).transpose();
    Pe /= term.restVolume(0);
    EXPECT_NEAR(v, term.restVolume(0) * W, 1e-12 * term.restVolume(0) * W);
    EXPECT_NEAR(Pe(0, 0), P11, 1e-9 * std::abs(P11));
    EXPECT_NEAR(Pe(1, 1), 0.0, 1e-9 * std::abs(P11));
  }
}

TEST(NeoHookean, UniaxialWithFreeLateralFacesSolvesToClosedFormStretch) {
  // Minimise with the faces x = 0 and x = L pulled to x = 0 and x = sL (only their x
  // coordinates set), symmetry planes y = 0 and z = 0, every other face free: the
  // minimiser must be homogeneous with the closed-form lateral stretch.
  const double L = 0.02, s = 1.3;
  const TetMesh mesh = test::makeBox(2, 2, 2, L, L, L);
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  const int n = mesh.nodeCount();
  std::vector<bool> fixedDof(3 * n, false);
  Vector x = homogeneous(mesh, Vec3(s, 1.0, 1.0).asDiagonal());
  for (int i = 0; i < n; ++i) {
    const Vec3 p = mesh.points.col(i);
    if (p.x() < 1e-12 || p.x() > L - 1e-12) fixedDof[3 * i] = true;
    if (p.y() < 1e-12) fixedDof[3 * i + 1] = true;
    if (p.z() < 1e-12) fixedDof[3 * i + 2] = true;
  }
  std::vector<int> freeDofs;
  for (int d = 0; d < 3 * n; ++d)
    if (!fixedDof[d]) freeDofs.push_back(d);
  const int m = static_cast<int>(freeDofs.size());
  double gnorm = INFINITY;
  for (int it = 0; it < 30 && gnorm > 1e-13; ++it) {
    const auto r = test::assemble(term, x);
    ASSERT_TRUE(r.feasible);
    Vector g(m);
    DenseMatrix H(m, m);
    for (int i = 0; i < m; ++i) {
      g[i] = r.gradient[freeDofs[i]];
      for (int j = 0; j < m; ++j) H(i, j) = r.hessian(freeDofs[i], freeDofs[j]);
    }
    gnorm = g.norm();
    const Vector dx = H.ldlt().solve(-g);
    double step = 1.0;
    for (;; step *= 0.5) {
      Vector trial = x;
      for (int i = 0; i < m; ++i) trial[freeDofs[i]] += step * dx[i];
      const auto rt = test::assemble(term, trial, false);
      if (rt.feasible && rt.value <= r.value + 1e-18) {
        x = trial;
        break;
      }
      ASSERT_GT(step, 1e-8);
    }
  }
  ASSERT_LT(gnorm, 1e-13);
  const double a = kLambda * s * s, b = kMu - kLambda * s, c = -kMu;
  const double t = std::sqrt((-b + std::sqrt(b * b - 4 * a * c)) / (2 * a));
  EXPECT_LT(t, 1.0);
  for (int i = 0; i < n; ++i) {
    const Vec3 p = mesh.points.col(i);
    EXPECT_NEAR(x[3 * i + 0], s * p.x(), 1e-12);
    EXPECT_NEAR(x[3 * i + 1], t * p.y(), 1e-12) << "node " << i;
    EXPECT_NEAR(x[3 * i + 2], t * p.z(), 1e-12) << "node " << i;
  }
}

TEST(NeoHookean, HydrostaticClosedForm) {
  const TetMesh mesh = test::makeBox(2, 2, 2, 0.02, 0.03, 0.04);
  const double volume = 0.02 * 0.03 * 0.04;
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  for (double s : {0.8, 1.2}) {
    const double J = s * s * s;
    const double W = 0.5 * kMu * (3 * s * s - 3 - 6 * std::log(s)) + 0.5 * kLambda * (J - 1) * (J - 1);
    const double p = kMu * (s - 1 / s) + kLambda * (J - 1) * s * s;
    const auto r = test::assemble(term, homogeneous(mesh, s * Mat3::Identity()), false);
    EXPECT_NEAR(r.value, volume * W, 1e-12 * volume * W);
    const Mat3 P = test::virialStress(r.gradient, mesh, volume);
    EXPECT_LT((P - p * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-10 * std::abs(p)) << P;
  }
}

TEST(NeoHookean, SimpleShearClosedForm) {
  // F = I + γ e1⊗e2: J = 1, W = μγ²/2, P = μγ (e1⊗e2 + e2⊗e1); λ plays no part.
  const TetMesh mesh = test::makeBox(2, 2, 2, 0.02, 0.02, 0.02);
  const double volume = 8e-6;
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  for (double gamma : {0.1, 0.6}) {
    Mat3 F = Mat3::Identity();
    F(0, 1) = gamma;
    const auto r = test::assemble(term, homogeneous(mesh, F), false);
    EXPECT_NEAR(r.value, volume * 0.5 * kMu * gamma * gamma, 1e-11 * volume * kMu * gamma * gamma);
    const Mat3 P = test::virialStress(r.gradient, mesh, volume);
    Mat3 expected = Mat3::Zero();
    expected(0, 1) = expected(1, 0) = kMu * gamma;
    EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-9 * kMu * gamma) << P;
  }
  // And the closed-form density helper agrees with a direct evaluation.
  Mat3 F;
  F << 1.1, 0.2, 0.0, -0.1, 0.9, 0.3, 0.05, 0.0, 1.2;
  EXPECT_NEAR(NeoHookeanTerm::density(kMu, kLambda, F.data()), closedFormW(F, kMu, kLambda), 1e-9);
}

TEST(NeoHookean, InvariantUnderRigidMotion) {
  std::mt19937 rng(11);
  const TetMesh mesh = jitteredBox(rng);
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  const Vector x = randomDeformation(mesh, rng, 0.3, 0.002);
  for (int trial = 0; trial < 3; ++trial) {
    const Mat3 R = test::randomRotation(rng);
    const Vector y = test::transformed(x, R, Vec3(0.3, -1.0, 2.0));
    const DenseMatrix Q = test::blockRotation(R, 4);
    for (int e = 0; e < term.elementCount(); e += 3) {
      const Vector xe = test::elementPositions(term, e, x), ye = test::elementPositions(term, e, y);
      double v = 0, w = 0;
      Vector g(12), gr(12);
      DenseMatrix H(12, 12), Hr(12, 12);
      ASSERT_TRUE(term.evaluateElement(e, xe.data(), v, g.data(), H.data()));
      ASSERT_TRUE(term.evaluateElement(e, ye.data(), w, gr.data(), Hr.data()));
      EXPECT_NEAR(w, v, 1e-10 * std::abs(v));
      EXPECT_LT((gr - Q * g).norm(), 1e-9 * g.norm());
      EXPECT_LT((Hr - Q * H * Q.transpose()).norm(), 1e-9 * H.norm());
      EXPECT_NEAR(term.elementJacobian(e, ye.data()), term.elementJacobian(e, xe.data()), 1e-12);
    }
  }
}

TEST(NeoHookean, InfeasibleConfigurationsReturnFalseWithoutNaN) {
  const TetMesh mesh = test::makeBox(1, 1, 1);
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  const Vector x = test::flatten(mesh.points);
  Vector xe = test::elementPositions(term, 0, x);
  double v = 7.0;
  Vector g(12);
  DenseMatrix H(12, 12);
  // Inverted: node 3 mirrored through the plane of the other three.
  Vector inverted = xe;
  {
    const Vec3 p0 = xe.segment<3>(0), p1 = xe.segment<3>(3), p2 = xe.segment<3>(6), p3 = xe.segment<3>(9);
    const Vec3 nrm = (p1 - p0).cross(p2 - p0).normalized();
    inverted.segment<3>(9) = p3 - 2 * nrm.dot(p3 - p0) * nrm;
  }
  EXPECT_FALSE(term.evaluateElement(0, inverted.data(), v, g.data(), H.data()));
  EXPECT_FALSE(std::isnan(v));
  EXPECT_LT(term.elementJacobian(0, inverted.data()), 0.0);
  EXPECT_NEAR(term.elementJacobian(0, inverted.data()), -1.0, 1e-12);
  // Flat: node 3 in the plane of the other three (J = 0 exactly for these coordinates).
  Vector flat = xe;
  flat.segment<3>(9) = (xe.segment<3>(0) + xe.segment<3>(3)) * 0.5;
  EXPECT_FALSE(term.evaluateElement(0, flat.data(), v, g.data(), H.data()));
  EXPECT_FALSE(term.evaluateElement(0, flat.data(), v, nullptr, nullptr));
  EXPECT_FALSE(std::isnan(v));
  // Non-finite positions.
  Vector bad = xe;
  bad[4] = NAN;
  EXPECT_FALSE(term.evaluateElement(0, bad.data(), v, g.data(), H.data()));
  bad[4] = INFINITY;
  EXPECT_FALSE(term.evaluateElement(0, bad.data(), v, g.data(), H.data()));
  EXPECT_FALSE(std::isnan(v));
  // Almost flat but positive: feasible and finite, with a large barrier.
  Vector thin = xe;
  thin.segment<3>(9) = flat.segment<3>(9) + (inverted.segment<3>(9) - flat.segment<3>(9)) * -1e-9;
  ASSERT_GT(term.elementJacobian(0, thin.data()), 0.0);
  EXPECT_TRUE(term.evaluateElement(0, thin.data(), v, g.data(), H.data()));
  EXPECT_TRUE(std::isfinite(v));
  EXPECT_TRUE(g.allFinite());
  EXPECT_TRUE(H.allFinite());
  EXPECT_TRUE(std::isinf(NeoHookeanTerm::density(kMu, kLambda, Mat3(-Mat3::Identity()).data())));
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The arrays of one lane-kernel call: element positions interleaved by lane (entry i of lane
// l at [i kLanes + l], as EnergyTerm::evaluateLanes takes them), and room for its results.
struct LaneGroup {
  static constexpr int L = EnergyTerm::kLanes;
  std::vector<double> x = std::vector<double>(12 * L), value = std::vector<double>(L),
                      gradient = std::vector<double>(12 * L), hessian = std::vector<double>(144 * L);
  void setLane(int l, const Vector& xe) {
    for (int i = 0; i < 12; ++i) x[i * L + l] = xe[i];
  }
};

// The lane kernel (one element per SIMD lane) must give each element the bits of
// evaluateElement: the assembly takes either path and its results must not depend on which.
// Every group size 1..kLanes, from every first element, on a strained jittered mesh; lanes
// past `count` hold an inverted element, which must neither fail the call nor leak out.
TEST(NeoHookean, LaneKernelHasTheBitsOfTheElementKernel) {
  std::mt19937 rng(21);
  const TetMesh mesh = jitteredBox(rng);
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  const Vector x = randomDeformation(mesh, rng, 0.3, 0.002);
  constexpr int L = EnergyTerm::kLanes;
  ASSERT_TRUE(term.hasLaneKernel());
  Vector inverted = test::elementPositions(term, 0, x);
  std::swap(inverted[0], inverted[3]);  // nodes 0 and 1 swap x: J changes sign
  std::swap(inverted[1], inverted[4]);
  std::swap(inverted[2], inverted[5]);
  {
    double v = 0;
    ASSERT_FALSE(term.evaluateElement(0, inverted.data(), v, nullptr, nullptr));
  }
  int compared = 0;
  for (int count = 1; count <= L; ++count)
    for (int first = 0; first + count <= term.elementCount(); ++first) {
      LaneGroup group;
      for (int l = 0; l < L; ++l)
        group.setLane(l, l < count ? test::elementPositions(term, first + l, x) : inverted);
      std::vector<double>&xl = group.x, &vl = group.value, &gl = group.gradient, &hl = group.hessian;
      ASSERT_TRUE(term.evaluateLanes(first, count, xl.data(), vl.data(), gl.data(), hl.data()));
      for (int l = 0; l < count; ++l) {
        const Vector xe = test::elementPositions(term, first + l, x);
        double v = 0;
        Vector g(12);
        DenseMatrix H(12, 12);
        ASSERT_TRUE(term.evaluateElement(first + l, xe.data(), v, g.data(), H.data()));
        ASSERT_TRUE(sameBits(vl[l], v)) << "element " << first + l;
        for (int i = 0; i < 12; ++i) ASSERT_TRUE(sameBits(gl[i * L + l], g[i])) << "gradient " << i;
        for (int i = 0; i < 144; ++i) ASSERT_TRUE(sameBits(hl[i * L + l], H.data()[i])) << "Hessian " << i;
        ++compared;
      }
      // Value and gradient alone, and the value alone, as the assembly asks for them.
      std::vector<double> vOnly(L), gOnly(12 * L);
      ASSERT_TRUE(term.evaluateLanes(first, count, xl.data(), vOnly.data(), gOnly.data(), nullptr));
      ASSERT_TRUE(term.evaluateLanes(first, count, xl.data(), vOnly.data(), nullptr, nullptr));
      for (int l = 0; l < count; ++l) {
        ASSERT_TRUE(sameBits(vOnly[l], vl[l]));
        for (int i = 0; i < 12; ++i) ASSERT_TRUE(sameBits(gOnly[i * L + l], gl[i * L + l]));
      }
    }
  EXPECT_GT(compared, 4 * term.elementCount() - 8);
}

// An infeasible element in any lane within `count` fails the whole group, as it fails
// evaluateElement.
TEST(NeoHookean, LaneKernelRefusesAGroupWithAnInfeasibleElement) {
  std::mt19937 rng(5);
  const TetMesh mesh = jitteredBox(rng);
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  const Vector x = randomDeformation(mesh, rng, 0.1, 0.001);
  constexpr int L = EnergyTerm::kLanes;
  for (int bad = 0; bad < L; ++bad)
    for (const double poison : {-1.0, double(NAN), double(INFINITY)}) {
      LaneGroup group;
      for (int l = 0; l < L; ++l) {
        Vector xe = test::elementPositions(term, l, x);
        if (l == bad) {
          if (poison < 0)
            xe.segment<3>(9) =
                xe.segment<3>(0) - (xe.segment<3>(9) - xe.segment<3>(0));  // node 3 through node 0
          else
            xe[7] = poison;
        }
        group.setLane(l, xe);
      }
      std::vector<double>&xl = group.x, &vl = group.value, &gl = group.gradient, &hl = group.hessian;
      EXPECT_FALSE(term.evaluateLanes(0, L, xl.data(), vl.data(), gl.data(), hl.data())) << "lane " << bad;
      EXPECT_FALSE(term.evaluateLanes(0, L, xl.data(), vl.data(), nullptr, nullptr)) << "lane " << bad;
      // The same group without the bad lane (it becomes padding) is feasible when it is last.
      if (bad == L - 1) {
        EXPECT_TRUE(term.evaluateLanes(0, L - 1, xl.data(), vl.data(), gl.data(), hl.data()));
      }
    }
}

}  // namespace
}  // namespace sutura

namespace sutura {
namespace {

// The reference of the projection, built apart from the term's closed form: K = ∂²W/∂F² =
// μ I + ψ'' vec(g) vec(g)ᵀ + ψ' ∂²J/∂F² from its index formula (∂²J/∂F_ij∂F_kl = ε_ikm ε_jln
// F_mn, vec F_ij at i + 3 j), clamped by a 9 x 9 eigensolver, mapped by D (δF = Σ_a δx_a d_aᵀ).
DenseMatrix stressDerivativeProjection(const Mat3& F, const Mat3& dmInv, double V, bool clamp) {
  const double J = F.determinant();
  const double dpsi = kLambda * (J - 1) - kMu / J, ddpsi = kLambda + kMu / (J * J);
  const Mat3 g = J * F.inverse().transpose();
  auto eps = [](int a, int b, int c) { return double((a - b) * (b - c) * (c - a)) / 2.0; };
  Eigen::Matrix<double, 9, 9> K;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
          double hJ = 0;
          for (int m = 0; m < 3; ++m)
            for (int n = 0; n < 3; ++n) hJ += eps(i, k, m) * eps(j, l, n) * F(m, n);
          K(i + 3 * j, k + 3 * l) = (i == k && j == l ? kMu : 0.0) + ddpsi * g(i, j) * g(k, l) + dpsi * hJ;
        }
  if (clamp) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eigen(K);
    K = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() *
        eigen.eigenvectors().transpose();
  }
  Eigen::Matrix<double, 9, 12> D = Eigen::Matrix<double, 9, 12>::Zero();
  for (int a = 0; a < 4; ++a) {
    const Vec3 d = a == 0 ? Vec3(-dmInv.colwise().sum().transpose()) : Vec3(dmInv.row(a - 1).transpose());
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) D(i + 3 * j, 3 * a + i) = d[j];
  }
  return V * D.transpose() * K * D;
}

// The projection through the stress derivative's closed-form eigensystem: unchanged (bitwise)
// where the element Hessian is PSD; elsewhere PSD, exactly symmetric, with the translations in
// its null space, and equal to the clamped K mapped to the element (the reference above).
TEST(NeoHookean, ProjectedHessianIsTheClampedStressDerivative) {
  const TetMesh mesh = test::makeBox(1, 1, 1, 0.02, 0.03, 0.025);
  const NeoHookeanTerm term(mesh, kMu, kLambda);
  const auto& tet = mesh.tets[term.meshTetrahedron(0)];
  Mat3 Dm;
  for (int a = 1; a < 4; ++a) Dm.col(a - 1) = mesh.points.col(tet[a]) - mesh.points.col(tet[0]);
  const Mat3 dmInv = Dm.inverse();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int changed = 0, unchanged = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // From mild to strong: compressions to J ~ 0.2 and stretches to J ~ 3, with shear.
    const double strain = trial < 50 ? 0.05 : 0.6;
    Mat3 F = Mat3::Identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F(i, j) += strain * u(rng);
    if (F.determinant() < 0.05) continue;
    Vector xe(12);
    for (int a = 0; a < 4; ++a) xe.segment<3>(3 * a) = F * mesh.points.col(tet[a]);
    double v = 0;
    DenseMatrix H(12, 12);
    ASSERT_TRUE(term.evaluateElement(0, xe.data(), v, nullptr, H.data()));
    const DenseMatrix exact = stressDerivativeProjection(F, dmInv, term.restVolume(0), false);
    const double scale = exact.cwiseAbs().maxCoeff();
    ASSERT_LT((H - exact).cwiseAbs().maxCoeff(), 1e-11 * scale) << "the reference's K is the kernel's";
    DenseMatrix P = H;
    const bool projected = term.projectElementHessian(0, xe.data(), P.data());
    const double lowest = Eigen::SelfAdjointEigenSolver<DenseMatrix>(exact).eigenvalues().minCoeff();
    if (!projected) {
      ++unchanged;
      EXPECT_EQ((P - H).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_GE(lowest, -1e-10 * scale) << "an indefinite Hessian left as it is, trial " << trial;
      continue;
    }
    ++changed;
    EXPECT_LT(lowest, 0.0) << "a PSD Hessian changed, trial " << trial;
    const DenseMatrix expected = stressDerivativeProjection(F, dmInv, term.restVolume(0), true);
    EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-10 * scale) << "trial " << trial;
    EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<DenseMatrix>(P).eigenvalues().minCoeff(), -1e-10 * scale);
    for (int c = 0; c < 3; ++c) {  // a translation
      Vector t = Vector::Zero(12);
      for (int a = 0; a < 4; ++a) t[3 * a + c] = 1;
      EXPECT_LT((P * t).cwiseAbs().maxCoeff(), 1e-10 * scale);
    }
  }
  EXPECT_GT(changed, 20);
  EXPECT_GT(unchanged, 20);
  std::printf("stress-derivative projection: %d elements changed, %d PSD as they were\n", changed, unchanged);
}

}  // namespace
}  // namespace sutura
