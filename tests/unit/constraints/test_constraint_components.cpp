// The constraint components: random unknowns X through every combination give positions
// x = P X + c that satisfy each condition to round-off, checked against the conditions'
// own definitions (not ConstraintSet's residuals alone); knitting between curves with
// different node counts; stick onto a non-matching surface, also just outside it;
// conflicts naming the node and both components; precedence.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "components/constraints/KnittingConstraint.h"
#include "components/constraints/PlaneConstraint.h"
#include "components/constraints/StickConstraint.h"
#include "tests/unit/constraints/ConstraintTestSupport.h"

namespace sutura {
namespace {

using test::ConstraintScene;
using test::Fields;

constexpr double L = 0.04;

Vec3 at(const Vector& x, int n) { return x.segment<3>(3 * n); }

// Nodes of `mesh` with coordinate `axis` equal to `value`, among `nodes`.
std::vector<int> where(const TetMesh& mesh, const std::vector<int>& nodes, int axis, double value) {
  std::vector<int> out;
  for (int n : nodes)
    if (std::abs(mesh.points(axis, n) - value) < 1e-12) out.push_back(n);
  return out;
}

TEST(ConstraintComponents, EveryCombinationHoldsForRandomUnknowns) {
  const double phi = 10.0;  // degrees
  ConstraintScene s(
      test::twoBoxes(L, 2, 3),
      {{"FixedConstraint", {{"name", "fix"}, {"region", "a_zmin"}}},
       {"PlaneConstraint", {{"name", "frontA"}, {"region", "a_ymin"}, {"normal", "0 1 0"}}},
       {"PlaneConstraint",
        {{"name", "tilted"}, {"region", "a_xmax"}, {"axisPoint", "0.04 0 0"}, {"angle", "10"}}},
       {"PlaneConstraint",
        {{"name", "frontB"}, {"region", "b_ymin"}, {"point", "0 0 0"}, {"normal", "0 2 0"}}},
       {"StickConstraint", {{"name", "stick"}, {"slave", "b_zmin"}, {"master", "a_zmax"}}},
       {"KnittingConstraint",
        {{"name", "knit"}, {"slave", "b_ymax_zmax"}, {"master", "a_xmin_ymax"}, {"start", "0 0.04 0.06"}}}});
  const TetMesh& m = s.mesh->value;
  ConstraintSet set = s.build();
  const AffineMap& map = set.map();
  ASSERT_EQ(map.fullSize(), 3 * m.nodeCount());
  auto stick = dynamic_cast<StickConstraint*>(s.components[4])->followPoints(m);
  ASSERT_EQ(stick.size(), 16u - 0u);  // all 16 nodes of B's bottom: none is a node of A
  std::mt19937 rng(42);
  for (int trial = 0; trial < 5; ++trial) {
    const Vector x = map.apply(test::randomVector(map.reducedSize(), rng));
    double worst = 0;
    auto check = [&](double r) { worst = std::max(worst, std::abs(r)); };
    for (int n : m.region("a_zmin").nodes) check((at(x, n) - m.points.col(n)).norm());
    for (int n : m.region("a_ymin").nodes) check(x[3 * n + 1]);
    for (int n : m.region("b_ymin").nodes) check(x[3 * n + 1]);
    // Half-plane at φ around the y axis through (L, 0, 0), from −z: x − L = tan φ z.
    const double t = std::tan(phi * std::numbers::pi / 180);
    for (int n : m.region("a_xmax").nodes)
      check((x[3 * n] - L - t * x[3 * n + 2]) * std::cos(phi * std::numbers::pi / 180));
    for (const auto& f : stick) {
      Vec3 q = Vec3::Zero();
      for (int j = 0; j < f.count; ++j) q += f.weights[j] * at(x, f.masters[j]);
      check((at(x, f.node) - q).norm());
    }
    // Knitting: slave node k at (kL/3, L, 2L) follows the master point at
    // (0, L, L − kL/3) on the master nodes at z = L, L/2, 0 (3 nodes for 4).
    const std::vector<int> master = {where(m, where(m, m.region("a_xmin_ymax").nodes, 2, L), 0, 0)[0],
                                     where(m, m.region("a_xmin_ymax").nodes, 2, L / 2)[0],
                                     where(m, m.region("a_xmin_ymax").nodes, 2, 0)[0]};
    for (int k = 0; k < 4; ++k) {
      const int node = where(m, m.region("b_ymax_zmax").nodes, 0, k * L / 3)[0];
      const double pos = 2.0 * k / 3.0;  // in master edges
      const int e = std::min(1, static_cast<int>(pos));
      const double w = pos - e;
      check((at(x, node) - ((1 - w) * at(x, master[e]) + w * at(x, master[e + 1]))).norm());
    }
    EXPECT_LT(worst, 1e-15) << "trial " << trial;
    EXPECT_LT(set.residuals(x).maxResidual, 1e-15);
  }
  // A's corner (L, 0, 0): fixed, and on both planes (they agree); the edge above it: a line.
  const int corner = where(m, where(m, where(m, m.region("a_xmax").nodes, 1, 0), 2, 0), 0, L)[0];
  EXPECT_EQ(set.status(corner), NodeStatus::Fixed);
  const int edge = where(m, where(m, m.region("a_xmax").nodes, 1, 0), 2, L / 2)[0];
  EXPECT_EQ(set.status(edge), NodeStatus::Line);  // plane y = 0 ∩ tilted plane
  for (const auto& f : stick) EXPECT_EQ(set.status(f.node), NodeStatus::Follow);
}

TEST(ConstraintComponents, StickTakesTheNearestElementJustOutside) {
  // B shifted by 0.25 of A's cell in x: its nodes at x = L + dx lie just outside A's top.
  const double dx = 0.005;
  ConstraintScene s(test::twoBoxes(L, 2, 3, dx),
                    {{"StickConstraint", {{"slave", "b_zmin"}, {"master", "a_zmax"}}}});
  const TetMesh& m = s.mesh->value;
  const auto follows = dynamic_cast<StickConstraint*>(s.components[0])->followPoints(m);
  ASSERT_EQ(follows.size(), 16u);
  for (const auto& f : follows) {
    const Vec3 p = m.points.col(f.node);
    Vec3 q = Vec3::Zero();
    double sum = 0;
    for (int j = 0; j < f.count; ++j) {
      q += f.weights[j] * m.points.col(f.masters[j]);
      EXPECT_GT(f.weights[j], 0);
      sum += f.weights[j];
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
    // The nearest point of A's top [0, L]² at z = L.
    const Vec3 expected(std::min(p.x(), L), p.y(), L);
    EXPECT_LT((q - expected).norm(), 1e-15) << "node " << f.node;
    EXPECT_NEAR(f.distance, std::max(0.0, p.x() - L), 1e-15);
  }
  // A node too far away is an error naming it and the gap.
  try {
    ConstraintScene far(test::twoBoxes(L, 2, 3, 0.03),
                        {{"StickConstraint", {{"slave", "b_zmin"}, {"master", "a_zmax"}}}});
    far.build();
    FAIL() << "far slave node accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "slave");
    EXPECT_NE(std::string(e.what()).find("maxGap"), std::string::npos) << e.what();
  }
}

TEST(ConstraintComponents, StickToACurve) {
  // B's bottom-front edge (4 nodes) sticks to A's top-front edge (3 nodes).
  ConstraintScene s(test::twoBoxes(L, 2, 3),
                    {{"StickConstraint", {{"slave", "b_ymin_zmin"}, {"master", "a_ymin_zmax"}}}});
  const TetMesh& m = s.mesh->value;
  ConstraintSet set = s.build();
  std::mt19937 rng(3);
  const Vector x = set.map().apply(test::randomVector(set.map().reducedSize(), rng));
  // Slave node at x = kL/3 follows the master point at the same x on the edge z = L, y = 0.
  const auto master = m.region("a_ymin_zmax").nodes;
  for (int n : m.region("b_ymin_zmin").nodes) {
    const double px = m.points(0, n);
    const int e = std::min(1, static_cast<int>(px / (L / 2)));
    const double w = px / (L / 2) - e;
    const int m0 = where(m, master, 0, e * L / 2)[0], m1 = where(m, master, 0, (e + 1) * L / 2)[0];
    EXPECT_LT((at(x, n) - ((1 - w) * at(x, m0) + w * at(x, m1))).norm(), 1e-15) << "node " << n;
  }
}

TEST(ConstraintComponents, FixedWithDisplacementAndPlaneAgreeingOrNot) {
  ConstraintScene s(
      mesh::makeBoxMesh(Vec3::Zero(), Vec3(L, L, L), {2, 2, 2}),
      {{"FixedConstraint", {{"name", "pull"}, {"region", "xmax"}, {"displacement", "0.01 0 0"}}},
       {"PlaneConstraint", {{"name", "slide"}, {"region", "ymin"}, {"normal", "0 1 0"}}}});
  const TetMesh& m = s.mesh->value;
  ConstraintSet set = s.build();  // xmax ∩ ymin: fixed at y = 0, which is on the plane: they agree
  const Vector x = set.map().apply(Vector::Zero(set.map().reducedSize()));
  for (int n : m.region("xmax").nodes)
    EXPECT_LT((at(x, n) - m.points.col(n) - Vec3(0.01, 0, 0)).norm(), 1e-16);
  EXPECT_TRUE(set.notes().empty());
}

std::string conflictMessage(const std::vector<std::pair<std::string, Fields>>& constraints) {
  try {
    ConstraintScene s(mesh::makeBoxMesh(Vec3::Zero(), Vec3(L, L, L), {2, 2, 2}), constraints);
    s.build();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConstraintComponents, ConflictsNameTheNodeAndBothComponents) {
  const std::string fixes = conflictMessage(
      {{"FixedConstraint", {{"name", "left"}, {"region", "xmin"}}},
       {"FixedConstraint", {{"name", "front"}, {"region", "ymin"}, {"displacement", "0 0.001 0"}}}});
  EXPECT_NE(fixes.find("conflicting constraints on node"), std::string::npos) << fixes;
  EXPECT_NE(fixes.find("FixedConstraint 'left'"), std::string::npos) << fixes;
  EXPECT_NE(fixes.find("FixedConstraint 'front'"), std::string::npos) << fixes;
  EXPECT_NE(fixes.find("rest position"), std::string::npos) << fixes;
  const std::string planes =
      conflictMessage({{"PlaneConstraint", {{"name", "p0"}, {"region", "xmin"}, {"normal", "1 0 0"}}},
                       {"PlaneConstraint",
                        {{"name", "p1"}, {"region", "xmin"}, {"point", "0.01 0 0"}, {"normal", "1 0 0"}}}});
  EXPECT_NE(planes.find("PlaneConstraint 'p0'"), std::string::npos) << planes;
  EXPECT_NE(planes.find("PlaneConstraint 'p1'"), std::string::npos) << planes;
  // A knitted node that is also fixed elsewhere than where its master goes.
  const std::string knit = conflictMessage(
      {{"FixedConstraint", {{"name", "hold"}, {"region", "xmax_zmax"}}},
       {"KnittingConstraint",
        {{"name", "knit"}, {"slave", "xmax_zmax"}, {"master", "xmin_zmax"}, {"start", "0 0 0.04"}}}});
  EXPECT_NE(knit.find("FixedConstraint 'hold'"), std::string::npos) << knit;
  EXPECT_NE(knit.find("KnittingConstraint 'knit'"), std::string::npos) << knit;
}

TEST(ConstraintComponents, PriorityDecidesAndTheLoserIsReported) {
  for (int winner = 0; winner < 2; ++winner) {
    ConstraintScene s(
        mesh::makeBoxMesh(Vec3::Zero(), Vec3(L, L, L), {2, 2, 2}),
        {{"FixedConstraint", {{"name", "left"}, {"region", "xmin"}, {"priority", winner == 0 ? "1" : "0"}}},
         {"FixedConstraint",
          {{"name", "front"},
           {"region", "ymin"},
           {"displacement", "0 0.001 0"},
           {"priority", winner == 1 ? "1" : "0"}}}});
    const TetMesh& m = s.mesh->value;
    ConstraintSet set = s.build();
    const Vector x = set.map().apply(Vector::Zero(set.map().reducedSize()));
    for (int n : where(m, m.region("xmin").nodes, 1, 0.0)) {
      const Vec3 expected = m.points.col(n) + (winner == 1 ? Vec3(0, 0.001, 0) : Vec3::Zero());
      EXPECT_LT((at(x, n) - expected).norm(), 1e-16);
    }
    ASSERT_EQ(set.notes().size(), 1u);
    EXPECT_EQ(set.notes()[0].rfind(winner == 0 ? "FixedConstraint 'front':" : "FixedConstraint 'left':", 0),
              0u)
        << set.notes()[0];  // the loser
  }
  // Knitting over a fixed curve with a higher priority: the follows win on the slave.
  ConstraintScene s(mesh::makeBoxMesh(Vec3::Zero(), Vec3(L, L, L), {2, 2, 2}),
                    {{"FixedConstraint", {{"name", "hold"}, {"region", "xmax_zmax"}}},
                     {"KnittingConstraint",
                      {{"name", "knit"},
                       {"slave", "xmax_zmax"},
                       {"master", "xmin_zmax"},
                       {"start", "0 0 0.04"},
                       {"priority", "2"}}}});
  ConstraintSet set = s.build();
  const TetMesh& m = s.mesh->value;
  for (int n : m.region("xmax_zmax").nodes) EXPECT_EQ(set.status(n), NodeStatus::Follow) << n;
}

TEST(ConstraintComponents, KnittingBetweenCurvesOfDifferentNodeCounts) {
  // A box of 4 x 3 cells: the top edges along x (5 nodes) and along y (4 nodes) share the
  // corner (0, 0, H): the start point. The slave's other end goes to the master's other end.
  const double lx = 0.04, ly = 0.03, h = 0.02;
  ConstraintScene s(mesh::makeBoxMesh(Vec3::Zero(), Vec3(lx, ly, h), {4, 3, 1}),
                    {{"KnittingConstraint",
                      {{"slave", "ymin_zmax"}, {"master", "xmin_zmax"}, {"startRegion", "xmin_ymin_zmax"}}}});
  const TetMesh& m = s.mesh->value;
  auto follows = dynamic_cast<KnittingConstraint*>(s.components[0])->followPoints(m);
  ASSERT_EQ(follows.size(), 4u);  // the shared start node follows nothing
  ConstraintSet set = s.build();
  std::mt19937 rng(9);
  const std::vector<int> master = m.region("xmin_zmax").nodes;  // sorted: increasing y
  for (int trial = 0; trial < 3; ++trial) {
    const Vector x = set.map().apply(test::randomVector(set.map().reducedSize(), rng));
    for (int n : m.region("ymin_zmax").nodes) {
      const double r = m.points(0, n) / lx;  // relative arc length on the slave
      if (r == 0) continue;
      const double pos = r * 3;  // master edges
      const int e = std::min(2, static_cast<int>(pos));
      const double w = pos - e;
      EXPECT_LT((at(x, n) - ((1 - w) * at(x, master[e]) + w * at(x, master[e + 1]))).norm(), 1e-15)
          << "node " << n;
    }
  }
  // Start given by a point instead of a region: the same map.
  ConstraintScene p(mesh::makeBoxMesh(Vec3::Zero(), Vec3(lx, ly, h), {4, 3, 1}),
                    {{"KnittingConstraint",
                      {{"slave", "ymin_zmax"}, {"master", "xmin_zmax"}, {"start", "-0.01 -0.01 0.02"}}}});
  auto same = dynamic_cast<KnittingConstraint*>(p.components[0])->followPoints(m);
  ASSERT_EQ(same.size(), follows.size());
  for (size_t i = 0; i < same.size(); ++i) EXPECT_EQ(same[i].weights, follows[i].weights);
}

TEST(ConstraintComponents, FieldErrors) {
  auto fieldOf = [](const std::string& type, const Fields& f) {
    try {
      ConstraintScene s(mesh::makeBoxMesh(Vec3::Zero(), Vec3(L, L, L), {2, 2, 2}), {{type, f}});
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(fieldOf("FixedConstraint", {{"region", "back"}}), "region");
  EXPECT_EQ(fieldOf("FixedConstraint", {}), "region");
  EXPECT_EQ(fieldOf("PlaneConstraint", {{"region", "xmin"}}), "normal");
  EXPECT_EQ(fieldOf("PlaneConstraint", {{"region", "xmin"}, {"normal", "0 0 0"}}), "normal");
  EXPECT_EQ(fieldOf("PlaneConstraint", {{"region", "xmin"}, {"normal", "1 0 0"}, {"angle", "3"}}), "angle");
  EXPECT_EQ(fieldOf("PlaneConstraint", {{"region", "xmin"}, {"axis", "1 0 0"}}), "angle");
  EXPECT_EQ(fieldOf("PlaneConstraint", {{"region", "xmin"}, {"angle", "10"}, {"axis", "0 0 1"}}),
            "axis");  // reference ∥ axis
  EXPECT_EQ(fieldOf("KnittingConstraint", {{"slave", "xmin"}, {"master", "xmax_zmax"}, {"start", "0 0 0"}}),
            "slave");
  EXPECT_EQ(fieldOf("KnittingConstraint", {{"slave", "xmin_zmax"}, {"master", "xmax_zmax"}}), "start");
  EXPECT_EQ(
      fieldOf("KnittingConstraint", {{"slave", "xmin_zmax"}, {"master", "xmin_zmax"}, {"start", "0 0 0"}}),
      "master");
  EXPECT_EQ(fieldOf("StickConstraint", {{"slave", "xmin"}, {"master", "all"}}), "master");
  EXPECT_EQ(fieldOf("StickConstraint", {{"slave", "xmin"}, {"master", "xmax"}}),
            "accepted");  // checked at build time
}

}  // namespace
}  // namespace sutura
