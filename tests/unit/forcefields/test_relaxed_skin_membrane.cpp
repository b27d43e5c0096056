// RelaxedSkinMembraneTerm: the tension-field energy of a membrane that cannot carry
// compression. Its natural width against the stationarity of W, each regime against closed
// form, exact derivatives in the wrinkled regime, and a stress that is continuous where the
// regime changes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "components/forcefields/RelaxedSkinMembrane.h"
#include "tests/unit/forcefields/ForceFieldTestSupport.h"

namespace sutura {
namespace {

// Skin of the scenes: E = 56 kPa, h = 1.55 mm, ν = 0.5.
constexpr double kMu = 56e3 * 1.55e-3 / 3.0, kLambda = 2 * kMu;

// W(λ1, λ2) of SkinMembrane.h for a principal stretch pair.
double W(double l1, double l2) {
  const double J = l1 * l2;
  return 0.5 * kMu * (l1 * l1 + l2 * l2 - 2 - 2 * std::log(J)) + 0.5 * kLambda * (J - 1) * (J - 1);
}

// One flat rest triangle with legs 30 mm and 20 mm (area 3e-4 m²) in the plane z = 0.
TetMesh triangle() {
  TetMesh mesh;
  mesh.points.resize(3, 3);
  mesh.points.col(0) = Vec3(0, 0, 0);
  mesh.points.col(1) = Vec3(0.03, 0, 0);
  mesh.points.col(2) = Vec3(0.005, 0.02, 0);
  return mesh;
}

const std::vector<std::array<int, 3>> kTriangles = {{0, 1, 2}};

// The triangle under x ↦ R F x (F in the sheet's plane, then a rotation out of it).
Vector deformed(const TetMesh& rest, const Mat3& F, const Mat3& R) {
  Vector x(9);
  for (int n = 0; n < 3; ++n) x.segment<3>(3 * n) = R * F * rest.points.col(n);
  return x;
}

Mat3 stretch(double a, double b, double shear = 0) {
  Mat3 F = Mat3::Identity();
  F(0, 0) = a;
  F(1, 1) = b;
  F(0, 1) = shear;
  return F;
}

double value(const EnergyTerm& term, const Vector& x) {
  double v = 0;
  EXPECT_TRUE(term.evaluateElement(0, x.data(), v, nullptr, nullptr));
  return v;
}

TEST(RelaxedSkinMembrane, NaturalWidthMakesWStationaryInTheFreeDirection) {
  const RelaxedSkinMembraneTerm term(triangle(), kTriangles, kMu, kLambda);
  EXPECT_NEAR(term.naturalWidth(1.0), 1.0, 1e-15);
  double previous = 1.0;
  for (double l2 : {1.05, 1.2, 1.5, 2.0}) {
    const double nu = term.naturalWidth(l2);
    const double h = 1e-6;
    EXPECT_NEAR((W(nu + h, l2) - W(nu - h, l2)) / (2 * h), 0.0, 1e-6 * kMu) << "lambda2 " << l2;
    EXPECT_LT(nu, previous);  // a strip in tension narrows
    previous = nu;
  }
}

TEST(RelaxedSkinMembrane, RegimesAgainstClosedForm) {
  const TetMesh rest = triangle();
  const double area = 3e-4;
  const RelaxedSkinMembraneTerm relaxed(rest, kTriangles, kMu, kLambda);
  const SkinMembraneTerm exact(rest, kTriangles, kMu, kLambda);
  std::mt19937 rng(3);
  const Mat3 R = test::randomRotation(rng);
  // Taut: both stretches above the natural widths: the membrane's own energy, to the bit.
  const Vector taut = deformed(rest, stretch(1.1, 1.2), R);
  EXPECT_EQ(relaxed.regime(1.1, 1.2), MembraneRegime::Taut);
  EXPECT_EQ(value(relaxed, taut), value(exact, taut));
  // Wrinkled: the energy of the strip at its natural width, whatever the compressed stretch.
  const double nu = relaxed.naturalWidth(1.2);
  for (double a : {0.6, 0.8, 0.95 * nu}) {
    EXPECT_EQ(relaxed.regime(a, 1.2), MembraneRegime::Wrinkled);
    const Vector x = deformed(rest, stretch(a, 1.2), R);
    EXPECT_NEAR(value(relaxed, x), area * W(nu, 1.2), 1e-12 * area * W(nu, 1.2)) << "a " << a;
    EXPECT_LT(value(relaxed, x), value(exact, x));  // relaxing lowers the energy
  }
  // Slack: compressed both ways (or stretched less than nothing): no energy, no force.
  const Vector slack = deformed(rest, stretch(0.9, 0.97), R);
  EXPECT_EQ(relaxed.regime(0.9, 0.97), MembraneRegime::Slack);
  double v = 1;
  Vector g(9);
  ASSERT_TRUE(relaxed.evaluateElement(0, slack.data(), v, g.data(), nullptr));
  EXPECT_EQ(v, 0.0);
  EXPECT_EQ(g.norm(), 0.0);
}

// At the rest shape (and at any equal stretch of 1 to within rounding) the three regimes
// meet; the triangle is taut there, with the membrane's Hessian, not the noise of a wrinkled
// Hessian computed from rounding (|H| of 1e16 before); compressed equally both ways it is
// slack.
TEST(RelaxedSkinMembrane, EqualStretchesAreTautOrSlackNotRoundingNoise) {
  const TetMesh rest = triangle();
  const RelaxedSkinMembraneTerm relaxed(rest, kTriangles, kMu, kLambda);
  const SkinMembraneTerm exact(rest, kTriangles, kMu, kLambda);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 R = test::randomRotation(rng);
    for (double a : {1.0, 1.0 + 1e-12, 1.0 + 1e-7}) {
      const Vector x = deformed(rest, stretch(a, a), R);
      double vr = 0, ve = 0;
      Vector gr(9), ge(9);
      Eigen::Matrix<double, 9, 9> hr, he;
      ASSERT_TRUE(relaxed.evaluateElement(0, x.data(), vr, gr.data(), hr.data()));
      ASSERT_TRUE(exact.evaluateElement(0, x.data(), ve, ge.data(), he.data()));
      EXPECT_EQ(vr, ve) << "a " << a;
      EXPECT_EQ((gr - ge).norm(), 0.0) << "a " << a;
      EXPECT_EQ((hr - he).norm(), 0.0) << "a " << a;
      EXPECT_LT(hr.norm(), 1e3 * kMu);
    }
    const Vector compressed = deformed(rest, stretch(0.99, 0.99), R);
    double v = 1;
    Vector g(9);
    Eigen::Matrix<double, 9, 9> h;
    ASSERT_TRUE(relaxed.evaluateElement(0, compressed.data(), v, g.data(), h.data()));
    EXPECT_EQ(v, 0.0);
    EXPECT_EQ(g.norm(), 0.0);
    EXPECT_EQ(h.norm(), 0.0);
  }
}

TEST(RelaxedSkinMembrane, WrinkledDerivativesMatchCentralDifferences) {
  const TetMesh rest = triangle();
  const RelaxedSkinMembraneTerm term(rest, kTriangles, kMu, kLambda);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int wrinkled = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Mat3 F = stretch(0.55 + 0.3 * (u(rng) + 1) / 2, 1.05 + 0.4 * (u(rng) + 1) / 2, 0.2 * u(rng));
    Vector x = deformed(rest, F, test::randomRotation(rng));
    for (int i = 0; i < 9; ++i) x[i] += 0.0005 * u(rng);  // out of the sheet's plane too
    const auto err = test::checkElementDerivatives(term, 0, x, 1e-8);
    EXPECT_LT(err.gradient, 1e-6) << "trial " << trial;
    EXPECT_LT(err.hessian, 1e-5) << "trial " << trial;
    EXPECT_LT(err.asymmetry, 1e-12 * kMu);
    // Count the trials that really were wrinkled (the regime of the actual C).
    const Eigen::Map<const Mat3> xe(x.data());
    Eigen::Matrix<double, 3, 2> ds;
    ds.col(0) = xe.col(1) - xe.col(0);
    ds.col(1) = xe.col(2) - xe.col(0);
    Mat2 dm;
    dm << 0.03, 0.005, 0.0, 0.02;
    const Eigen::Matrix<double, 3, 2> Fp = ds * dm.inverse();
    const Eigen::Vector2d c = Eigen::SelfAdjointEigenSolver<Mat2>(Fp.transpose() * Fp).eigenvalues();
    wrinkled += term.regime(std::sqrt(c[0]), std::sqrt(c[1])) == MembraneRegime::Wrinkled;
  }
  EXPECT_GE(wrinkled, 30);
}

TEST(RelaxedSkinMembrane, StressIsContinuousWhereTheRegimeChanges) {
  const TetMesh rest = triangle();
  const RelaxedSkinMembraneTerm term(rest, kTriangles, kMu, kLambda);
  const Mat3 R = Mat3::Identity();
  const double l2 = 1.25, nu = term.naturalWidth(l2);
  auto gradient = [&](double a, double b) {
    const Vector x = deformed(rest, stretch(a, b), R);
    double v = 0;
    Vector g(9);
    EXPECT_TRUE(term.evaluateElement(0, x.data(), v, g.data(), nullptr));
    return g;
  };
  // Taut | wrinkled at λ1 = ν(λ2), and wrinkled | slack at λ2 = 1.
  const double eps = 1e-7;
  const Vector tautSide = gradient(nu * (1 + eps), l2), wrinkledSide = gradient(nu * (1 - eps), l2);
  EXPECT_LT((tautSide - wrinkledSide).norm(), 1e-5 * tautSide.norm());
  const Vector wrinkledEdge = gradient(0.8, 1 + eps), slackEdge = gradient(0.8, 1 - eps);
  EXPECT_LT((wrinkledEdge - slackEdge).norm(), 1e-5 * tautSide.norm());
}

}  // namespace
}  // namespace sutura
