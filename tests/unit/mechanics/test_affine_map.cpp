// Projection of a guess onto the constraints: x -> X with x ≈ P X + c.
#include <gtest/gtest.h>

#include "framework/mechanics/ConstraintSet.h"

namespace sutura {
namespace {

// Three nodes: 0 on the plane z = 0, 1 free, 2 follows the midpoint of 0 and 1.
ConstraintSet threeNodes() {
  ConstraintSet set(3);
  set.plane(0, Vec3(0, 0, 1), 0.0, "plane");
  set.follow(2, {0, 1}, {0.5, 0.5}, "follow");
  set.build();
  return set;
}

TEST(AffineMap, ReduceIsExactForAGuessThatSatisfiesTheConstraints) {
  ConstraintSet set = threeNodes();
  Vector x(9);
  x << 1, 2, 0, 3, 4, 5, 2, 3, 2.5;
  const Vector X = set.map().reduce(x);
  EXPECT_LT((set.map().apply(X) - x).lpNorm<Eigen::Infinity>(), 1e-14);
}

TEST(AffineMap, ReducingOverOwnersKeepsMastersWhereTheGuessPutsThem) {
  ConstraintSet set = threeNodes();
  Vector x(9);
  x << 1, 2, 0.5, 3, 4, 5, 100, 100, 100;  // node 0 off its plane, the follower far away
  std::vector<int> ownRows;
  for (int n = 0; n < 3; ++n)
    if (set.unknownCount(n) > 0)
      for (int d = 0; d < 3; ++d) ownRows.push_back(3 * n + d);
  ASSERT_EQ(ownRows.size(), 6u);
  const Vector projected = set.map().apply(set.map().reduce(x, ownRows));
  // Node 0: projected onto z = 0; node 1: unchanged; node 2: the midpoint of the two.
  EXPECT_NEAR((projected.segment<3>(0) - Vec3(1, 2, 0)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((projected.segment<3>(3) - Vec3(3, 4, 5)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((projected.segment<3>(6) - Vec3(2, 3, 2.5)).norm(), 0.0, 1e-14);
  // The plain least-squares fit lets the far follower drag its masters.
  const Vector dragged = set.map().apply(set.map().reduce(x));
  EXPECT_GT((dragged.segment<3>(3) - Vec3(3, 4, 5)).norm(), 1.0);
}

}  // namespace
}  // namespace sutura
