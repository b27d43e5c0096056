// SkinBending (components/forcefields/SkinBending.h): the discrete-shell hinge energy of the
// skin.
//   - exact derivatives (central differences), zero at rest, invariant under rigid motions;
//   - one hinge folded by a known angle has k (3 D |e|² / 2 (A1 + A2)) times its square;
//   - a flat equilateral sheet wrapped onto a sphere of radius r has the mean-curvature
//     energy D/2 (2/r)² per unit area, to the mesh's accuracy (the constant's calibration);
//   - a surface whose triangles are not consistently oriented is an error naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "components/forcefields/SkinBending.h"
#include "framework/core/Node.h"
#include "framework/core/SceneLoader.h"
#include "framework/mechanics/EnergyComponent.h"
#include "framework/mechanics/MeshProvider.h"
#include "tests/support/InitError.h"
#include "tests/unit/forcefields/ForceFieldTestSupport.h"

namespace sutura {
namespace {

constexpr double kD = 2.3e-5;  // N m: about the skin's (E 56 kPa, h 1.55 mm, nu 0.5)

double totalEnergy(const EnergyTerm& term, const Vector& x) { return test::assemble(term, x, false).value; }

// The box's top face under SkinBending, and its rest mesh.
struct TopFace {
  std::unique_ptr<Scene> scene;
  const TetMesh* mesh = nullptr;
  std::unique_ptr<EnergyTerm> term;
  TopFace() {
    scene = loadSceneFromString(R"(<Scene>
  <BoxGenerator name="box" size="0.04 0.04 0.04" divisions="3 3 3"/>
  <SkinBending name="bend" mesh="@/box" region="zmax"/>
</Scene>)");
    scene->linkAndInit();
    mesh = &dynamic_cast<MeshProvider*>(scene->root().component("box"))->mesh();
    term = dynamic_cast<EnergyComponent*>(scene->root().component("bend"))->makeTerm(*mesh);
  }
};

TEST(SkinBending, DerivativesAreExactAndTheEnergyIsZeroAtRestAndUnderRigidMotions) {
  TopFace top;
  ASSERT_EQ(top.term->elementCount(), 3 * 3 * 3 - 6);  // 9 cells x 2 triangles: 27 edges, 12 on the border
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.003);
  Vector x = top.mesh->positions();
  EXPECT_EQ(totalEnergy(*top.term, x), 0.0);
  for (int i = 0; i < x.size(); ++i) x[i] += n(rng);
  for (int e = 0; e < top.term->elementCount(); ++e) {
    const auto err =
        test::checkElementDerivatives(*top.term, e, test::elementPositions(*top.term, e, x), 1e-7);
    EXPECT_LT(err.gradient, 1e-6) << e;
    EXPECT_LT(err.hessian, 1e-5) << e;
    EXPECT_LT(err.asymmetry, 1e-12) << e;
  }
  const double E = totalEnergy(*top.term, x);
  EXPECT_GT(E, 0);
  const Vector moved = test::transformed(x, test::randomRotation(rng), Vec3(0.3, -0.1, 0.2));
  EXPECT_NEAR(totalEnergy(*top.term, moved), E, 1e-12 * E);
  // With and without derivatives, the same value (the line search's path is plain doubles).
  std::vector<double> g(12), H(144);
  for (int e = 0; e < top.term->elementCount(); ++e) {
    const Vector xe = test::elementPositions(*top.term, e, x);
    double plain = 0, full = 0;
    ASSERT_TRUE(top.term->evaluateElement(e, xe.data(), plain, nullptr, nullptr));
    ASSERT_TRUE(top.term->evaluateElement(e, xe.data(), full, g.data(), H.data()));
    EXPECT_NEAR(plain, full, 1e-14 * std::max(full, 1e-30));
  }
}

TEST(SkinBending, OneHingeFoldedByAKnownAngle) {
  // Two right triangles on the edge (0,0,0)-(L,0,0), the second turned by phi about it.
  const double L = 0.01, w = 0.004, phi = 0.3;
  Eigen::Matrix3Xd rest(3, 4);
  rest << 0, L, 0.3 * L, 0.6 * L,  //
      0, 0, w, -w,                 //
      0, 0, 0, 0;
  const std::vector<std::array<int, 3>> triangles = {{0, 1, 2}, {1, 0, 3}};
  const auto topology = surfaceHinges(triangles);
  ASSERT_EQ(topology.size(), 1u);
  const SkinBendingTerm term(restHinges(topology, triangles, rest, kD));
  const double k = 3 * kD * L * L / (2 * (L * w / 2 + L * w / 2));
  EXPECT_NEAR(term.hinges()[0].stiffness, k, 1e-15 * k);
  EXPECT_EQ(term.hinges()[0].restAngle, 0.0);
  Vector x(12);
  for (int n = 0; n < 4; ++n) x.segment<3>(3 * n) = rest.col(n);
  x.segment<3>(9) = Vec3(0.6 * L, -w * std::cos(phi), w * std::sin(phi));  // node 3 turned about the edge
  double value = 0;
  ASSERT_TRUE(term.evaluateElement(0, x.data(), value, nullptr, nullptr));
  EXPECT_NEAR(value, k * phi * phi, 1e-12 * k * phi * phi);
}

TEST(SkinBending, AFlatSheetWrappedOntoASphereHasTheMeanCurvatureEnergy) {
  // An equilateral lattice (spacing a) on a disc of radius R, rest flat, its nodes moved onto
  // the sphere of radius r through their arc length from the centre (an isometry along radii).
  const double r = 0.05, R = 0.02;
  for (const double a : {0.002, 0.001}) {
    Eigen::Matrix3Xd rest(3, 0);
    std::map<std::pair<int, int>, int> id;
    const int m = int(R / a) + 2;
    for (int j = -m; j <= m; ++j)
      for (int i = -m; i <= m; ++i) {
        const Vec3 p(a * (i + 0.5 * j), a * j * std::sqrt(3.0) / 2, 0);
        if (p.norm() > R) continue;
        id[{i, j}] = int(rest.cols());
        rest.conservativeResize(3, rest.cols() + 1);
        rest.col(rest.cols() - 1) = p;
      }
    std::vector<std::array<int, 3>> triangles;
    for (const auto& [ij, n] : id) {
      const auto at = [&](int di, int dj) {
        const auto f = id.find({ij.first + di, ij.second + dj});
        return f == id.end() ? -1 : f->second;
      };
      if (at(1, 0) >= 0 && at(0, 1) >= 0) triangles.push_back({n, at(1, 0), at(0, 1)});
      if (at(1, 0) >= 0 && at(1, -1) >= 0) triangles.push_back({n, at(1, -1), at(1, 0)});
    }
    const SkinBendingTerm term(restHinges(surfaceHinges(triangles), triangles, rest, kD));
    Vector x(3 * rest.cols());
    for (int n = 0; n < rest.cols(); ++n) {
      const double s = rest.col(n).norm(), angle = s / r;
      const Vec3 dir = s > 0 ? Vec3(rest.col(n) / s) : Vec3(1, 0, 0);
      x.segment<3>(3 * n) = r * std::sin(angle) * dir + Vec3(0, 0, r * (1 - std::cos(angle)));
    }
    // Border edges carry no hinge: the energy is compared on the area the hinges own, a
    // third of each triangle per interior edge.
    auto restArea = [&](int t) {
      const auto& tri = triangles[t];
      return 0.5 * Vec3(rest.col(tri[1]) - rest.col(tri[0]))
                       .cross(Vec3(rest.col(tri[2]) - rest.col(tri[0])))
                       .norm();
    };
    double ownedArea = 0;
    for (const HingeTopology& h : surfaceHinges(triangles))
      ownedArea += (restArea(h.triangles[0]) + restArea(h.triangles[1])) / 3;
    const double expected = 0.5 * kD * (2 / r) * (2 / r) * ownedArea;
    EXPECT_NEAR(totalEnergy(term, x) / expected, 1.0, 0.02) << "spacing " << a;
  }
}

TEST(SkinBending, ASurfaceNotConsistentlyOrientedIsAnError) {
  EXPECT_THROW(surfaceHinges({{0, 1, 2}, {0, 1, 3}}), std::invalid_argument);             // the same way
  EXPECT_THROW(surfaceHinges({{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}), std::invalid_argument);  // three on an edge
  EXPECT_EQ(surfaceHinges({{0, 1, 2}, {1, 0, 3}}).size(), 1u);
  const std::string error = test::initError(R"(<Scene>
  <BoxGenerator name="box" size="0.04 0.04 0.04" divisions="2 2 2"/>
  <SkinBending name="bend" mesh="@/box" region="all"/>
</Scene>)",
                                            "bend.xml");
  EXPECT_NE(error.find("SkinBending 'bend' field 'region'"), std::string::npos) << error;
}

}  // namespace
}  // namespace sutura
