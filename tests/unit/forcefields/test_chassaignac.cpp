// ChassaignacTerm: the paper's J4 with the smoothed norm, against closed form, derivatives
// at small and large displacements, objectivity of the rest + deformed pair.
#include <gtest/gtest.h>

#include <cmath>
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
  // Far beyond ε it is the paper's c A |u| (minus c A ε).
  const Vec3 u(0.02, 0, 0);
  const auto r = test::assemble(term, test::transformed(test::flatten(mesh.points), Mat3::Identity(), u));
  EXPECT_NEAR(r.value, c * area * 0.02, c * area * eps * 1.001);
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
