// The suture's first guess: it satisfies the suture constraints and, once projected onto
// them the way StageSolve does (AffineMap::reduce), inverts no tetrahedron.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "components/breast/BreastMeshGenerator.h"
#include "components/breast/WedgeClosingGuess.h"
#include "components/breast/WedgeClosingMap.h"
#include "framework/core/SceneLoader.h"
#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/MeshProvider.h"
#include "framework/mechanics/constraints/CurveParametrisation.h"
#include "framework/mechanics/constraints/KnittingMap.h"
#include "framework/mechanics/constraints/Planes.h"

namespace sutura::breast {
namespace {

ClosingNodes closingNodes(const TetMesh& m) {
  ClosingNodes c;
  c.cutLeft = m.region("cutLeft").nodes;
  c.cutRight = m.region("cutRight").nodes;
  if (m.hasRegion("rearLeft")) c.slidingLeft = m.region("rearLeft").nodes;
  if (m.hasRegion("rearRight")) c.slidingRight = m.region("rearRight").nodes;
  return c;
}

// The suture stage's conditions, as the scenes declare them: back fixed (priority 0),
// trunk plane on ΓC and suture plane on the cut faces (priority 1: the cut-face plane wins
// where the back meets a cut face), γR knitted onto γL by relative arc length from A.
AffineMap sutureConstraints(const TetMesh& m, double thetaDeg) {
  ConstraintSet set(m);
  set.setPrecedence("back", 0);
  set.setPrecedence("trunk", 1);
  set.setPrecedence("plane", 1);
  set.fixAt(m.region("back").nodes, m.positions(), "back");
  set.planeAll(m.region("chassaignac").nodes, Vec3::UnitY(), 0.0, "trunk");
  const auto plane =
      constraints::halfPlaneAtAngle(Vec3::Zero(), Vec3::UnitY(), -Vec3::UnitZ(), thetaDeg).plane;
  set.planeAll(m.region("cutFaces").nodes, plane.normal, plane.offset, "plane");
  const Vec3 apex = m.points.col(m.region("apex").nodes[0]);
  const auto slave = constraints::parametriseCurve(m, "sutureRight", apex);
  const auto master = constraints::parametriseCurve(m, "sutureLeft", apex);
  for (const auto& f : constraints::knittingMap(slave, master, m.points))
    set.follow(f.node, f.masterNodes(), f.masterWeights(), "knitting");
  return set.build();
}

struct Case {
  double alphaL, alphaR, theta, rear, perturbation;
};

double projectedMinJacobian(const Case& c, double* guessResidual = nullptr) {
  BreastShape s;
  s.alphaLeftDeg = c.alphaL;
  s.alphaRightDeg = c.alphaR;
  s.rearLeftDeg = s.rearRightDeg = c.rear;
  s.perturbation = c.perturbation;
  const TetMesh m = generateBreastMesh(s);
  WedgeClosing closing;
  closing.alphaLeftDeg = c.alphaL;
  closing.alphaRightDeg = c.alphaR;
  closing.thetaDeg = c.theta;
  closing.blendHeight = automaticBlendHeight(m, closing, closingNodes(m));
  const Vector guess = closeWedge(m, closing, closingNodes(m));
  EXPECT_GT(minJacobian(m, guess), 0.0) << "unprojected guess";
  const AffineMap map = sutureConstraints(m, c.theta);
  const Vector projected = map.apply(map.reduce(guess));
  if (guessResidual) *guessResidual = (projected - guess).lpNorm<Eigen::Infinity>();
  return minJacobian(m, projected);
}

TEST(WedgeClosing, PaperCasesAreNotInvertedAfterProjection) {
  // §6.2 symmetric, §6.3 asymmetric (θ = signed mean), §6.4 symmetric front + rear.
  for (const Case& c : {Case{30, 30, 0, 0, 0}, Case{15, 45, 15, 0, 0}, Case{30, 30, 0, 30, 0},
                        Case{15, 45, 15, 0, 0.2}, Case{30, 30, 0, 30, 0.2}}) {
    double residual = 0;
    EXPECT_GT(projectedMinJacobian(c, &residual), 0.05) << c.alphaL << " " << c.alphaR << " rear " << c.rear;
    // The guess already satisfies the constraints, up to the knitted nodes sliding along
    // the suture line (non-matching meshes) by less than a meridian step.
    EXPECT_LT(residual, (c.perturbation > 0 ? 0.5 : 1e-9) * 0.09 / 6) << c.alphaL << " " << c.alphaR;
  }
}

TEST(WedgeClosing, AsymmetricSweepIsNotInverted) {
  for (double alphaR = 15; alphaR <= 60; alphaR += 5) {
    const double theta = 0.5 * (alphaR - 15);
    EXPECT_GT(projectedMinJacobian({15, alphaR, theta, 0, 0.2}), 0.05) << "alphaR " << alphaR;
  }
  for (double alphaR = 15; alphaR <= 60; alphaR += 15)
    EXPECT_GT(projectedMinJacobian({30, alphaR, 0.5 * (alphaR - 30), 30, 0.2}), 0.05)
        << "rear, alphaR " << alphaR;
  // θ anywhere inside the wedge, including on a cut face (a face then turns by 60 deg).
  for (double theta : {-15.0, 0.0, 30.0, 45.0})
    EXPECT_GT(projectedMinJacobian({15, 45, theta, 20, 0}), 0.05) << theta;
  EXPECT_GT(projectedMinJacobian({60, 60, 0, 0, 0}), 0.05);
}

TEST(WedgeClosing, GuessKeepsTheBackAndPutsTheFacesOnTheSuturePlane) {
  BreastShape s;
  s.alphaLeftDeg = 15;
  s.alphaRightDeg = 45;
  const TetMesh m = generateBreastMesh(s);
  WedgeClosing closing{15, 45, 15, 0.03};
  const Vector x = closeWedge(m, closing, closingNodes(m));
  std::set<int> cut(m.region("cutFaces").nodes.begin(), m.region("cutFaces").nodes.end());
  for (int n : m.region("back").nodes)
    if (!cut.count(n)) {
      EXPECT_LT((x.segment<3>(3 * n) - m.points.col(n)).norm(), 1e-15);
    }
  const auto half = constraints::halfPlaneAtAngle(Vec3::Zero(), Vec3::UnitY(), -Vec3::UnitZ(), 15);
  for (int n : cut) {
    EXPECT_NEAR(half.plane.signedDistance(x.segment<3>(3 * n)), 0.0, 1e-12);
    EXPECT_TRUE(half.contains(x.segment<3>(3 * n), 1e-12));
  }
  // Rotation about the axis: ρ and y unchanged everywhere.
  for (int n = 0; n < m.nodeCount(); ++n) {
    EXPECT_NEAR(std::hypot(x[3 * n], x[3 * n + 2]), std::hypot(m.points(0, n), m.points(2, n)), 1e-15);
    EXPECT_EQ(x[3 * n + 1], m.points(1, n));
  }
  // Both suture lines land on the same curve of Πθ.
  for (const auto& f : constraints::knittingMap(
           constraints::parametriseCurve(m, "sutureRight", Vec3(0, s.apexHeight(), 0)),
           constraints::parametriseCurve(m, "sutureLeft", Vec3(0, s.apexHeight(), 0)), m.points)) {
    Vec3 target = Vec3::Zero();
    for (int k = 0; k < f.count; ++k) target += f.weights[k] * x.segment<3>(3 * f.masters[k]);
    EXPECT_LT((x.segment<3>(3 * f.node) - target).norm(), 1e-12);
  }
}

// The continuation steps of the suture stage turn each node by a part of its closing turn:
// the cut faces then lie on the half-planes turned part-way from their open angles to θ.
TEST(WedgeClosing, PartOfTheClosingTurnsTheFacesPartWay) {
  BreastShape s;
  s.alphaLeftDeg = 15;
  s.alphaRightDeg = 45;
  s.rearLeftDeg = s.rearRightDeg = 30;
  const TetMesh m = generateBreastMesh(s);
  WedgeClosing closing{15, 45, 15, 0.03};
  const std::vector<double> turns = closingTurns(m, closing, closingNodes(m));
  const Vector full = closeWedge(m, closing, closingNodes(m));
  EXPECT_LT((turnAroundAxis(m.positions(), turns, 1.0) - full).lpNorm<Eigen::Infinity>(), 1e-15);
  for (double t : {0.25, 0.5}) {
    // Half the turn, then the other half from there, is the whole turn.
    const Vector part = turnAroundAxis(m.positions(), turns, t);
    EXPECT_LT((turnAroundAxis(part, turns, 1 - t) - full).lpNorm<Eigen::Infinity>(), 1e-15);
    for (const auto& [region, from] : {std::pair{"cutLeft", -15.0}, std::pair{"cutRight", 45.0}}) {
      const auto half =
          constraints::halfPlaneAtAngle(Vec3::Zero(), Vec3::UnitY(), -Vec3::UnitZ(), from + t * (15 - from));
      for (int n : m.region(region).nodes) {
        EXPECT_NEAR(half.plane.signedDistance(part.segment<3>(3 * n)), 0.0, 1e-12) << region << " t " << t;
        EXPECT_TRUE(half.contains(part.segment<3>(3 * n), 1e-12));
      }
    }
    EXPECT_GT(minJacobian(m, part), 0.0) << t;
  }
  // The fixed back does not turn.
  std::set<int> cut(m.region("cutFaces").nodes.begin(), m.region("cutFaces").nodes.end());
  for (int n : m.region("back").nodes) {
    if (!cut.count(n)) {
      EXPECT_LT(std::abs(turns[n]), 1e-12) << n;
    }
  }
}

TEST(WedgeClosing, ComponentDefaultsAndChecks) {
  auto scene = loadSceneFromString(R"(<Scene>
      <BreastGeometry name="breast" alphaL="15" alphaR="45"/>
      <WedgeClosingGuess name="closing" alphaL="@breast.alphaL" alphaR="@breast.alphaR"/>
    </Scene>)");
  scene->linkAndInit();
  auto* guess = dynamic_cast<WedgeClosingGuess*>(scene->components().back());
  ASSERT_NE(guess, nullptr);
  EXPECT_DOUBLE_EQ(guess->thetaDegrees(), 15.0);  // the signed mean (45 - 15) / 2
  auto* geometry = dynamic_cast<MeshProvider*>(scene->components().front());
  const Vector x = guess->initialPositions(geometry->mesh());
  EXPECT_GT(minJacobian(geometry->mesh(), x), 0.0);

  auto outside =
      loadSceneFromString(R"(<Scene><WedgeClosingGuess alphaL="15" alphaR="45" theta="50"/></Scene>)");
  EXPECT_THROW(outside->linkAndInit(), InputError);
  auto missing = loadSceneFromString(R"(<Scene>
      <BreastGeometry name="breast"/>
      <WedgeClosingGuess name="closing" slidingLeft="noSuchRegion"/>
    </Scene>)");
  missing->linkAndInit();
  auto* g = dynamic_cast<WedgeClosingGuess*>(missing->components().back());
  EXPECT_THROW(g->initialPositions(dynamic_cast<MeshProvider*>(missing->components().front())->mesh()),
               InputError);
}

}  // namespace
}  // namespace sutura::breast
