// ConstraintSet on its own: composition, precedence, follow chains and cycles, the
// numbering of the unknowns and the affine map it builds.
#include <gtest/gtest.h>

#include <string>

#include "framework/mechanics/ConstraintSet.h"

namespace sutura {
namespace {

// The InputError thrown by build(); fails the test when build() does not throw.
InputError buildError(ConstraintSet& set) {
  try {
    set.build();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "build() did not throw";
  return InputError("no error");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Vec3 positionOf(const ConstraintSet& set, const Vector& X, int node) {
  return set.map().apply(X).segment<3>(3 * node);
}

TEST(ConstraintSet, FollowCycleIsAnInputErrorNamingTheCycleAndItsComponents) {
  ConstraintSet set(4);
  set.follow(0, {1}, {1.0}, "knitA");
  set.follow(1, {2}, {1.0}, "knitB");
  set.follow(2, {0}, {1.0}, "knitC");
  const InputError e = buildError(set);
  EXPECT_TRUE(contains(e.message(), "follow conditions form a cycle: 0 -> 1 -> 2 -> 0")) << e.what();
  EXPECT_TRUE(contains(e.message(), "(declared by knitA)")) << e.what();
  EXPECT_EQ(e.component(), "knitA");
  EXPECT_FALSE(set.built());
}

TEST(ConstraintSet, FollowCycleEnteredFromOutsideNamesOnlyTheCycle) {
  ConstraintSet set(4);
  set.follow(0, {1}, {1.0}, "tail");
  set.follow(1, {2, 3}, {0.5, 0.5}, "loopA");
  set.follow(3, {1}, {1.0}, "loopB");
  const InputError e = buildError(set);
  EXPECT_TRUE(contains(e.message(), "cycle: 1 -> 3 -> 1 ")) << e.what();
  EXPECT_EQ(e.component(), "loopA");
}

TEST(ConstraintSet, AFixedNodeOfHigherPriorityBreaksAFollowCycle) {
  ConstraintSet set(3);
  set.follow(0, {1}, {1.0}, "knit");
  set.follow(1, {0}, {1.0}, "knit");
  set.fix(1, Vec3(1, 2, 3), "clamp");
  set.setPrecedence("clamp", 1);
  set.build();
  EXPECT_EQ(set.status(1), NodeStatus::Fixed);
  EXPECT_EQ(set.status(0), NodeStatus::Follow);
  EXPECT_TRUE(set.conditions()[1].dropped);
  const Vector X = Vector::Zero(set.map().reducedSize());
  EXPECT_EQ(positionOf(set, X, 0), Vec3(1, 2, 3));
}

TEST(ConstraintSet, ChainOfFollowsIsSubstituted) {
  ConstraintSet set(4);
  set.follow(0, {1}, {1.0}, "knit");
  set.follow(1, {2, 3}, {0.25, 0.75}, "knit");
  set.fix(2, Vec3(4, 0, 0), "clamp");
  set.build();
  EXPECT_EQ(set.status(0), NodeStatus::Follow);
  EXPECT_EQ(set.status(1), NodeStatus::Follow);
  EXPECT_EQ(set.map().reducedSize(), 3);  // only node 3 is free
  Vector X(3);
  X << 8, 4, 0;
  EXPECT_NEAR((positionOf(set, X, 0) - Vec3(7, 3, 0)).norm(), 0.0, 1e-14);
}

TEST(ConstraintSet, TwoAgreeingFollowsOnOneNodeAreComposed) {
  ConstraintSet set(4);
  set.follow(3, {0, 1}, {0.5, 0.5}, "knitA");
  set.follow(3, {1, 0}, {0.5, 0.5}, "knitB");  // the same point, masters listed otherwise
  set.build();
  EXPECT_EQ(set.status(3), NodeStatus::Follow);
  EXPECT_FALSE(set.conditions()[0].dropped);
  EXPECT_FALSE(set.conditions()[1].dropped);
  EXPECT_TRUE(set.notes().empty());
}

TEST(ConstraintSet, TwoDisagreeingFollowsHigherPriorityWins) {
  ConstraintSet set(4);
  set.follow(3, {0}, {1.0}, "knitA");
  set.follow(3, {1}, {1.0}, "knitB");
  set.setPrecedence("knitB", 2);
  set.build();
  EXPECT_TRUE(set.conditions()[0].dropped);
  EXPECT_FALSE(set.conditions()[1].dropped);
  EXPECT_EQ(set.conditions()[0].droppedBy, 1);  // component index of knitB
  Vector X = Vector::Zero(set.map().reducedSize());
  X.segment<3>(set.firstUnknown(1)) = Vec3(1, 2, 3);
  EXPECT_EQ(positionOf(set, X, 3), Vec3(1, 2, 3));
}

TEST(ConstraintSet, TwoDisagreeingFollowsOfEqualPriorityThrowNamingBoth) {
  ConstraintSet set(4);
  set.follow(3, {0}, {1.0}, "knitA");
  set.follow(3, {1}, {1.0}, "knitB");
  const InputError e = buildError(set);
  EXPECT_TRUE(contains(e.message(), "knitA")) << e.what();
  EXPECT_TRUE(contains(e.message(), "knitB")) << e.what();
  EXPECT_TRUE(contains(e.message(), "conflicting constraints on node 3")) << e.what();
  EXPECT_TRUE(contains(e.message(), "the two follow conditions give different positions")) << e.what();
  EXPECT_EQ(e.field(), "priority");
}

TEST(ConstraintSet, FollowAgreeingWithAPlaneKeepsBoth) {
  ConstraintSet set(3);
  set.planeAll({0, 1, 2}, Vec3(0, 0, 1), 0.5, "cutFace");
  set.follow(2, {0, 1}, {0.5, 0.5}, "knit");  // masters on the same plane
  set.build();
  EXPECT_EQ(set.status(2), NodeStatus::Follow);
  EXPECT_EQ(set.status(0), NodeStatus::Plane);
  for (const Condition& c : set.conditions()) EXPECT_FALSE(c.dropped);
  const Vector X = Vector::Random(set.map().reducedSize());
  EXPECT_NEAR(positionOf(set, X, 2).z(), 0.5, 1e-14);
  EXPECT_LT(set.residuals(set.map().apply(X)).maxResidual, 1e-14);
}

TEST(ConstraintSet, FollowViolatingAPlaneOfEqualPriorityThrows) {
  ConstraintSet set(3);
  set.plane(2, Vec3(0, 0, 1), 0.0, "floor");
  set.follow(2, {0, 1}, {0.5, 0.5}, "knit");  // free masters: the followed point leaves the plane
  const InputError e = buildError(set);
  EXPECT_TRUE(contains(e.message(), "the followed point does not satisfy it")) << e.what();
  EXPECT_TRUE(contains(e.message(), "floor")) << e.what();
  EXPECT_EQ(e.component(), "knit");
}

TEST(ConstraintSet, FollowViolatingAPlaneLosesOrWinsByPriority) {
  {
    ConstraintSet set(3);
    set.plane(2, Vec3(0, 0, 1), 0.0, "floor");
    set.follow(2, {0, 1}, {0.5, 0.5}, "knit");
    set.setPrecedence("knit", 1);
    set.build();
    EXPECT_EQ(set.status(2), NodeStatus::Follow);
    EXPECT_TRUE(set.conditions()[0].dropped);
    EXPECT_FALSE(set.conditions()[1].dropped);
  }
  {
    ConstraintSet set(3);
    set.plane(2, Vec3(0, 0, 1), 0.0, "floor");
    set.follow(2, {0, 1}, {0.5, 0.5}, "knit");
    set.setPrecedence("floor", 1);
    set.build();
    EXPECT_EQ(set.status(2), NodeStatus::Plane);
    EXPECT_FALSE(set.conditions()[0].dropped);
    EXPECT_TRUE(set.conditions()[1].dropped);
  }
}

TEST(ConstraintSet, IntersectingPlanesAndAFixOnThemCompose) {
  ConstraintSet set(3);
  set.plane(0, Vec3(1, 0, 0), 1.0, "a");
  set.plane(0, Vec3(0, 1, 0), 2.0, "b");
  set.plane(1, Vec3(0, 0, 2), 6.0, "a");  // normalised: z = 3
  set.fix(1, Vec3(5, 5, 3), "b");         // on that plane
  set.build();
  EXPECT_EQ(set.status(0), NodeStatus::Line);
  EXPECT_EQ(set.status(1), NodeStatus::Fixed);
  EXPECT_EQ(set.status(2), NodeStatus::Free);
  EXPECT_EQ(set.map().reducedSize(), 1 + 3);
  for (const Condition& c : set.conditions()) EXPECT_FALSE(c.dropped);
}

TEST(ConstraintSet, EqualPriorityFixOffAPlaneThrowsNamingBoth) {
  ConstraintSet set(2);
  set.plane(1, Vec3(0, 0, 1), 0.0, "floor");
  set.fix(1, Vec3(0, 0, 1), "clamp");
  const InputError e = buildError(set);
  EXPECT_TRUE(contains(e.message(), "floor")) << e.what();
  EXPECT_TRUE(contains(e.message(), "clamp")) << e.what();
  EXPECT_TRUE(contains(e.message(), "the fixed position is off the other condition")) << e.what();
  EXPECT_TRUE(contains(e.message(), "higher priority")) << e.what();
}

TEST(ConstraintSet, EqualPriorityParallelPlanesThrow) {
  ConstraintSet set(1);
  set.plane(0, Vec3(0, 0, 1), 0.0, "low");
  set.plane(0, Vec3(0, 0, 1), 1.0, "high");
  const InputError e = buildError(set);
  EXPECT_TRUE(contains(e.message(), "the planes have no common point with it")) << e.what();
  EXPECT_EQ(e.component(), "high");
}

TEST(ConstraintSet, EqualPriorityTwoFixesThrowAndTheRestPositionIsNamed) {
  TetMesh rest;
  rest.points = Eigen::Matrix3Xd::Zero(3, 2);
  rest.points.col(1) = Vec3(0.25, 0, 0);
  ConstraintSet set(rest);
  set.fix(1, Vec3(0, 0, 0), "left");
  set.fix(1, Vec3(1, 0, 0), "right");
  const InputError e = buildError(set);
  EXPECT_TRUE(contains(e.message(), "node 1 (rest position (0.25, 0, 0))")) << e.what();
  EXPECT_TRUE(contains(e.message(), "left")) << e.what();
  EXPECT_TRUE(contains(e.message(), "right")) << e.what();
}

TEST(ConstraintSet, DroppedConditionsAreNotedPerComponentPair) {
  ConstraintSet set(8);
  for (int n = 0; n < 7; ++n) set.plane(n, Vec3(0, 0, 1), 0.0, "floor");
  for (int n = 0; n < 7; ++n) set.fix(n, Vec3(0, 0, 1), "clamp");
  set.setPrecedence("clamp", 3);
  set.build();
  ASSERT_EQ(set.notes().size(), 1u);
  EXPECT_EQ(set.notes()[0],
            "floor: plane condition dropped on 7 node(s) (0, 1, 2, 3, 4, ...) where clamp (priority 3) wins "
            "over priority 0");
  for (int n = 0; n < 7; ++n) EXPECT_EQ(set.status(n), NodeStatus::Fixed);
  // The dropped planes are reported, not satisfied.
  const ResidualReport r = set.residuals(set.map().apply(Vector::Zero(set.map().reducedSize())));
  ASSERT_EQ(r.perComponent.size(), 2u);
  EXPECT_EQ(r.perComponent[0].component, "floor");
  EXPECT_EQ(r.perComponent[0].dropped, 7);
  EXPECT_EQ(r.perComponent[0].nodes, 0);
  EXPECT_EQ(r.perComponent[1].nodes, 7);
  // A rebuild after raising the planes starts afresh.
  set.setPrecedence("floor", 5);
  set.build();
  ASSERT_EQ(set.notes().size(), 1u);
  EXPECT_TRUE(contains(set.notes()[0], "clamp: fix condition dropped on 7 node(s)")) << set.notes()[0];
  for (int n = 0; n < 7; ++n) EXPECT_EQ(set.status(n), NodeStatus::Plane);
}

TEST(ConstraintSet, NumberingFollowsNodeOrderWhateverTheDeclarationOrder) {
  auto declare = [](ConstraintSet& set, bool reversed) {
    if (reversed) {
      set.follow(4, {0, 2}, {0.5, 0.5}, "knit");
      set.fix(3, Vec3(1, 1, 1), "clamp");
      set.plane(1, Vec3(0, 1, 0), 2.0, "cut");
    } else {
      set.plane(1, Vec3(0, 1, 0), 2.0, "cut");
      set.fix(3, Vec3(1, 1, 1), "clamp");
      set.follow(4, {0, 2}, {0.5, 0.5}, "knit");
    }
  };
  ConstraintSet a(5), b(5);
  declare(a, false);
  declare(b, true);
  a.build();
  b.build();
  const int expectedFirst[5] = {0, 3, 5, -1, -1};
  const int expectedCount[5] = {3, 2, 3, 0, 0};
  for (int n = 0; n < 5; ++n) {
    EXPECT_EQ(a.firstUnknown(n), expectedFirst[n]) << "node " << n;
    EXPECT_EQ(a.unknownCount(n), expectedCount[n]) << "node " << n;
    EXPECT_EQ(b.firstUnknown(n), a.firstUnknown(n)) << "node " << n;
  }
  EXPECT_EQ(a.map().reducedSize(), 8);
  EXPECT_EQ(Eigen::MatrixXd(a.map().P), Eigen::MatrixXd(b.map().P));
  EXPECT_EQ(a.map().c, b.map().c);
}

TEST(ConstraintSet, MapReproducesPositionsThatSatisfyTheConditions) {
  ConstraintSet set(6);
  set.plane(0, Vec3(1, 1, 0), 1.0, "cut");
  set.plane(1, Vec3(0, 0, 1), -0.5, "floor");
  set.plane(1, Vec3(1, 0, 0), 0.25, "wall");
  set.fix(2, Vec3(0.1, 0.2, 0.3), "clamp");
  set.follow(4, {0, 1, 3}, {0.2, 0.3, 0.5}, "knit");
  set.follow(5, {4, 2}, {0.5, 0.5}, "stick");
  set.build();
  // Positions satisfying every condition, built by hand.
  Vector x(18);
  const Vec3 n0 = Vec3(1, 1, 0).normalized();
  const Vec3 p0 = Vec3(3, -1, 7);  // projected onto the plane n0·f = 1/|(1,1,0)|
  const Vec3 f0 = p0 - (n0.dot(p0) - 1.0 / std::sqrt(2.0)) * n0;
  const Vec3 f1(0.25, 4, -0.5), f2(0.1, 0.2, 0.3), f3(-2, 5, 1);
  const Vec3 f4 = 0.2 * f0 + 0.3 * f1 + 0.5 * f3;
  const Vec3 f5 = 0.5 * f4 + 0.5 * f2;
  x << f0, f1, f2, f3, f4, f5;
  ASSERT_LT(set.residuals(x).maxResidual, 1e-14);
  const Vector X = set.map().reduce(x);
  EXPECT_LT((set.map().apply(X) - x).lpNorm<Eigen::Infinity>(), 1e-13);
  // And any X gives positions that satisfy them.
  const Vector Y = Vector::Random(set.map().reducedSize());
  EXPECT_LT(set.residuals(set.map().apply(Y)).maxResidual, 1e-14);
  EXPECT_EQ(set.status(4), NodeStatus::Follow);
  EXPECT_EQ(set.status(5), NodeStatus::Follow);
  EXPECT_EQ(set.status(1), NodeStatus::Line);
  EXPECT_EQ(set.map().reducedSize(), 2 + 1 + 0 + 3);
}

}  // namespace
}  // namespace sutura
