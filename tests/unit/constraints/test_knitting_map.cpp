// The suturing map g (KnittingMap.h) on curves where node index and arc length differ:
// unevenly spaced, non-matching, curved chains. The expected barycentric weights are
// computed here from the node positions alone (cumulative chord lengths, relative arc
// length, the master edge that contains it), independently of CurveParametrisation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "framework/base/Error.h"
#include "framework/mechanics/constraints/CurveParametrisation.h"
#include "framework/mechanics/constraints/KnittingMap.h"

namespace sutura::constraints {
namespace {

// Relative arc length of each node of a chain given by its points in order.
std::vector<double> relativeArc(const std::vector<Vec3>& p) {
  std::vector<double> s(p.size(), 0.0);
  for (size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  for (double& v : s) v /= s.back();
  return s;
}

struct Curves {
  Eigen::Matrix3Xd points;
  std::vector<int> slave, master;  // node indices, each chain from its start end
};

// Two chains sharing no node: slave nodes 0..ns-1, master nodes ns..ns+nm-1.
Curves makeCurves(const std::vector<Vec3>& slave, const std::vector<Vec3>& master) {
  Curves c;
  c.points.resize(3, static_cast<Eigen::Index>(slave.size() + master.size()));
  for (size_t i = 0; i < slave.size(); ++i) {
    c.points.col(static_cast<Eigen::Index>(i)) = slave[i];
    c.slave.push_back(static_cast<int>(i));
  }
  for (size_t i = 0; i < master.size(); ++i) {
    c.points.col(static_cast<Eigen::Index>(slave.size() + i)) = master[i];
    c.master.push_back(static_cast<int>(slave.size() + i));
  }
  return c;
}

// Checks every follow point of knittingMap(slave, master) against weights from the
// relative arc lengths of the two point lists.
void expectArcLengthWeights(const std::vector<Vec3>& slave, const std::vector<Vec3>& master,
                            const std::string& what) {
  SCOPED_TRACE(what);
  const Curves c = makeCurves(slave, master);
  const auto ps = parametriseChain(c.slave, c.points, slave.front(), "slave");
  const auto pm = parametriseChain(c.master, c.points, master.front(), "master");
  const auto follows = knittingMap(ps, pm, c.points);
  ASSERT_EQ(follows.size(), slave.size());  // no shared node: every slave node follows
  const std::vector<double> rs = relativeArc(slave), rm = relativeArc(master);
  const int nm = static_cast<int>(master.size());
  for (size_t i = 0; i < slave.size(); ++i) {
    const FollowPoint& f = follows[i];
    EXPECT_EQ(f.node, c.slave[i]);
    // The master edge [rm[e], rm[e+1]] holding rs[i], and the weight of its far node.
    int e = 0;
    while (e < nm - 2 && rm[e + 1] < rs[i]) ++e;
    const double t = (rs[i] - rm[e]) / (rm[e + 1] - rm[e]);
    // The followed point, by weights and directly on the master polyline.
    const Vec3 expected = (1 - t) * master[e] + t * master[e + 1];
    Vec3 q = Vec3::Zero();
    double sum = 0;
    for (int j = 0; j < f.count; ++j) {
      q += f.weights[j] * c.points.col(f.masters[j]);
      sum += f.weights[j];
    }
    EXPECT_NEAR(sum, 1.0, 1e-15) << "slave node " << i;
    EXPECT_LT((q - expected).norm(), 1e-14) << "slave node " << i << " at relative arc " << rs[i];
    if (i == 0 || i + 1 == slave.size()) {
      ASSERT_EQ(f.count, 1) << "an end follows an end";
      EXPECT_EQ(f.masters[0], i == 0 ? c.master.front() : c.master.back());
      continue;
    }
    ASSERT_EQ(f.count, 2) << "slave node " << i;
    // The edge is the expected one, or a neighbour when the point is on their common node.
    if (f.masters[0] == c.master[e]) {
      EXPECT_EQ(f.masters[1], c.master[e + 1]);
      EXPECT_NEAR(f.weights[0], 1 - t, 1e-13) << "slave node " << i;
      EXPECT_NEAR(f.weights[1], t, 1e-13) << "slave node " << i;
    } else {
      EXPECT_TRUE(t < 1e-12 || t > 1 - 1e-12) << "slave node " << i << " on another edge";
    }
    EXPECT_NEAR(f.distance, (slave[i] - expected).norm(), 1e-14);
  }
}

TEST(KnittingMap, UnevenStraightCurvesFollowRelativeArcLengthNotIndex) {
  // Slave: 6 nodes on the x axis, spacings 1, 4, 1, 1, 3 cm (length 10 cm).
  // Master: 4 nodes on a parallel line, spacings 5, 1, 2 cm (length 8 cm).
  // Slave node 2 is at 5/10 of its length: by index it would be at 2/5.
  const std::vector<Vec3> slave = {{0, 0, 0},    {0.01, 0, 0}, {0.05, 0, 0},
                                   {0.06, 0, 0}, {0.07, 0, 0}, {0.10, 0, 0}};
  const std::vector<Vec3> master = {{0, 0.02, 0}, {0.05, 0.02, 0}, {0.06, 0.02, 0}, {0.08, 0.02, 0}};
  expectArcLengthWeights(slave, master, "straight, uneven");
  // A hand check of one node: slave node 2 (relative 0.5) follows master point 0.5 × 8 =
  // 4 cm along, on edge 0 at weight t = 4/5: (0.04, 0.02, 0).
  const Curves c = makeCurves(slave, master);
  const auto f = knittingMap(parametriseChain(c.slave, c.points, slave.front(), "s"),
                             parametriseChain(c.master, c.points, master.front(), "m"), c.points);
  ASSERT_EQ(f[2].count, 2);
  EXPECT_EQ(f[2].masters[0], c.master[0]);
  EXPECT_EQ(f[2].masters[1], c.master[1]);
  EXPECT_NEAR(f[2].weights[1], 0.8, 1e-15);
  EXPECT_NEAR(f[2].distance, std::hypot(0.01, 0.02), 1e-15);
  // Slave node 4 (relative 0.7) follows 5.6 cm along: edge 1 (5 to 6 cm) at t = 0.6.
  EXPECT_EQ(f[4].masters[0], c.master[1]);
  EXPECT_NEAR(f[4].weights[1], 0.6, 1e-13);
}

TEST(KnittingMap, UnevenCurvedNonMatchingCurves) {
  // Random node spacings on two different arcs of circles (so chord and index both
  // differ from arc), with different node counts; both directions of knitting.
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> step(0.2, 3.0);
  auto arc = [&](int n, double radius, double z) {
    std::vector<double> a(n, 0.0);
    for (int i = 1; i < n; ++i) a[i] = a[i - 1] + step(rng);
    std::vector<Vec3> p;
    for (int i = 0; i < n; ++i) {
      const double angle = 1.2 * a[i] / a.back();
      p.push_back(Vec3(radius * std::cos(angle), radius * std::sin(angle), z + 0.01 * a[i] / a.back()));
    }
    return p;
  };
  for (int trial = 0; trial < 4; ++trial) {
    const auto s = arc(7 + trial, 0.05, 0.0);
    const auto m = arc(5 + 2 * trial, 0.06, 0.01);
    expectArcLengthWeights(s, m, "slave onto master, trial " + std::to_string(trial));
    expectArcLengthWeights(m, s, "master onto slave, trial " + std::to_string(trial));
  }
}

TEST(KnittingMap, StartIsTheEndNearestToTheStartPoint) {
  // The same uneven chains given in reverse node order, with the start point at their
  // first points: the map is the one of the forward order.
  const std::vector<Vec3> slave = {{0, 0, 0}, {0.01, 0, 0}, {0.05, 0, 0}, {0.10, 0, 0}};
  const std::vector<Vec3> master = {{0, 0.02, 0}, {0.07, 0.02, 0}, {0.08, 0.02, 0}};
  const Curves c = makeCurves(slave, master);
  std::vector<int> rs(c.slave.rbegin(), c.slave.rend()), rm(c.master.rbegin(), c.master.rend());
  const auto forward = knittingMap(parametriseChain(c.slave, c.points, Vec3(-0.01, 0, 0), "s"),
                                   parametriseChain(c.master, c.points, Vec3(-0.01, 0, 0), "m"), c.points);
  const auto reversed = knittingMap(parametriseChain(rs, c.points, Vec3(-0.01, 0, 0), "s"),
                                    parametriseChain(rm, c.points, Vec3(-0.01, 0, 0), "m"), c.points);
  ASSERT_EQ(forward.size(), reversed.size());
  for (size_t i = 0; i < forward.size(); ++i) {
    EXPECT_EQ(forward[i].node, reversed[i].node);
    EXPECT_EQ(forward[i].masters, reversed[i].masters);
    EXPECT_EQ(forward[i].weights, reversed[i].weights);
  }
  // Slave node 2 at relative 0.5 follows 4 cm along the master: edge 0 at 4/7.
  EXPECT_NEAR(forward[2].weights[1], 4.0 / 7.0, 1e-15);
}

}  // namespace
}  // namespace sutura::constraints
