// ChassaignacTerm: the paper's J4 with the smoothed norm, against closed form, derivatives
// at small and large displacements, objectivity of the rest + deformed pair.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "components/forcefields/Chassaignac.h"
#include "framework/base/Error.h"
#include "tests/unit/forcefields/ForceFieldTestSupport.h"

namespace sutura {
namespace {

using test::DenseMatrix;

TetMesh backSheet() {
  // The box's face y = 0 is the sliding layer.
  TetMesh mesh = test::makeBox(2, 1, 2, 0.04, 0.02, 0.04);
  Region back;
  back.name = "back";
  back.kind = RegionKind::Surface;
  for (const auto& tri : mesh.regions.at("boundary").triangles)
    if (mesh.points(1, tri[0]) == 0 && mesh.points(1, tri[1]) == 0 && mesh.points(1, tri[2]) == 0)
      back.triangles.push_back(tri);
  mesh.addRegion(back);
  return mesh;
}

TEST(Chassaignac, UniformSlidingClosedForm) {
  // Every node slides by u: J4 = c A φ(u), since Σ_T |T|/3 Σ_i = A per node weight.
  const TetMesh mesh = backSheet();
  const double c = 500.0, eps = 1e-4, area = 0.04 * 0.04;
  const ChassaignacTerm term(mesh, mesh.regions.at("back").triangles, c, eps);
  for (double d : {0.0, 1e-6, 1e-4, 0.01}) {
    const Vec3 u(d, 0, -0.5 * d);
    const auto r = test::assemble(term, test::transformed(test::flatten(mesh.points), Mat3::Identity(), u));
    const double phi = u.squaredNorm() / (std::sqrt(u.squaredNorm() + eps * eps) + eps);  // no cancellation
    // u is recovered as (X + u) − X: relative round-off about 1e-17 m / |u|.
    EXPECT_NEAR(r.value, c * area * phi, 1e-9 * c * area * std::max(phi, 1e-12)) << "d = " << d;
  }
  // Far beyond ε it is the paper's c A |u| minus c A ε: φ(u) − (|u| − ε) = ε²/(|u| + ...) <
  // ε²/(2|u|) = 2.5e-7 m here, a tolerance that tells |u| − ε from |u| and from |u| + ε
  // (both 1e-4 m away).
  const Vec3 u(0.02, 0, 0);
  const auto r = test::assemble(term, test::transformed(test::flatten(mesh.points), Mat3::Identity(), u));
  const double tolerance = eps * eps / (2 * u.norm());
  EXPECT_NEAR(r.value, c * area * (u.norm() - eps), c * area * tolerance);
  EXPECT_GT(r.value, c * area * (u.norm() - eps));  // φ(u) > |u| − ε for every u
  EXPECT_LT(std::abs(r.value - c * area * (u.norm() - eps)), 0.01 * c * area * eps);
}

// Lumped area of each node of a surface region: a third of the area of every triangle
// that has it, computed here from the node positions.
std::map<int, double> nodeAreas(const TetMesh& mesh, const std::string& region) {
  std::map<int, double> out;
  for (const auto& t : mesh.region(region).triangles) {
    const Vec3 a = mesh.points.col(t[0]), b = mesh.points.col(t[1]), d = mesh.points.col(t[2]);
    const double area = 0.5 * (b - a).cross(d - a).norm();
    for (int n : t) out[n] += area / 3;
  }
  return out;
}

TEST(Chassaignac, OneNodeDisplacedClosedForm) {
  // Only node n moves by u: J4 = c φ(u) Σ_{T ∋ n} |T|/3, whatever the node's place in its
  // triangles (a weight of 1/3 for every node of a triangle, not 1/2, 1/4, 1/4), and the
  // force on n is c A_n u/sqrt(|u|² + ε²), zero elsewhere. Every node of the layer, at
  // displacements below, near and above ε.
  TetMesh mesh = backSheet();
  // Uneven triangles: move the inner nodes of the layer within its plane first.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  for (int n : mesh.region("back").nodes)
    if (mesh.points(0, n) > 0 && mesh.points(0, n) < 0.04 && mesh.points(2, n) > 0 &&
        mesh.points(2, n) < 0.04) {
      mesh.points(0, n) += jitter(rng);
      mesh.points(2, n) += jitter(rng);
    }
  const double c = 400.0, eps = 1e-4;
  const ChassaignacTerm term(mesh, mesh.regions.at("back").triangles, c, eps);
  const auto areas = nodeAreas(mesh, "back");
  ASSERT_GE(areas.size(), 9u);
  double totalArea = 0;
  for (const auto& [n, a] : areas) totalArea += a;
  EXPECT_NEAR(totalArea, 0.04 * 0.04, 1e-15);
  for (const auto& [node, lumped] : areas) {
    for (double d : {3e-5, 1e-4, 5e-3}) {
      const Vec3 u = d * Vec3(0.6, -0.48, 0.64);  // |u| = d
      Vector x = test::flatten(mesh.points);
      x.segment<3>(3 * node) += u;
      const auto r = test::assemble(term, x);
      const double s = std::sqrt(d * d + eps * eps);
      const double phi = d * d / (s + eps);
      EXPECT_NEAR(r.value, c * lumped * phi, 1e-10 * c * lumped * phi) << "node " << node << " d " << d;
      EXPECT_LT((r.gradient.segment<3>(3 * node) - c * lumped / s * u).norm(), 1e-9 * c * lumped * d / s)
          << "node " << node;
      EXPECT_NEAR(r.gradient.norm(), r.gradient.segment<3>(3 * node).norm(), 1e-12 * c * lumped)
          << "only the displaced node feels a force";
    }
  }
}

TEST(Chassaignac, DerivativesMatchCentralDifferences) {
  const TetMesh mesh = backSheet();
  const ChassaignacTerm term(mesh, mesh.regions.at("back").triangles, 300.0, 1e-3);
  std::mt19937 rng(9);
  for (double scale : {1e-4, 1e-3, 1e-2}) {
    std::uniform_real_distribution<double> u(-scale, scale);
    Vector x = test::flatten(mesh.points);
    for (int i = 0; i < x.size(); ++i) x[i] += u(rng);
    for (int e = 0; e < term.elementCount(); ++e) {
      const auto err =
          test::checkElementDerivatives(term, e, test::elementPositions(term, e, x), 1e-3 * scale);
      EXPECT_LT(err.gradient, 1e-6) << "scale " << scale;
      EXPECT_LT(err.hessian, 1e-5) << "scale " << scale;
      EXPECT_EQ(err.asymmetry, 0.0);
    }
  }
}

TEST(Chassaignac, InvariantWhenRestAndDeformedRotateTogether) {
  std::mt19937 rng(12);
  const TetMesh mesh = backSheet();
  std::uniform_real_distribution<double> u(-0.003, 0.003);
  Vector x = test::flatten(mesh.points);
  for (int i = 0; i < x.size(); ++i) x[i] += u(rng);
  const ChassaignacTerm term(mesh, mesh.regions.at("back").triangles, 200.0);
  const auto r = test::assemble(term, x);
  const Mat3 R = test::randomRotation(rng);
  TetMesh rotated = mesh;
  rotated.points = R * mesh.points;
  const ChassaignacTerm rotatedTerm(rotated, rotated.regions.at("back").triangles, 200.0);
  const auto s = test::assemble(rotatedTerm, test::transformed(x, R, Vec3::Zero()));
  EXPECT_NEAR(s.value, r.value, 1e-12 * r.value);
  const DenseMatrix Q = test::blockRotation(R, mesh.nodeCount());
  EXPECT_LT((s.gradient - Q * r.gradient).norm(), 1e-10 * r.gradient.norm());
  EXPECT_LT((s.hessian - Q * r.hessian * Q.transpose()).norm(), 1e-10 * r.hessian.norm());
}

}  // namespace
}  // namespace sutura
