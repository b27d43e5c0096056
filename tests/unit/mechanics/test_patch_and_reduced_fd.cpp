// The mechanics assembled through the constraint components and the reduced system:
// the patch test (an affine map prescribed on the boundary of a distorted mesh is
// reproduced inside to round-off) and central finite differences of the reduced energy
// E(X) = Ê(P X + c) with every force field and every kind of constraint at once.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <random>

#include "components/forcefields/Chassaignac.h"
#include "components/forcefields/Gravity.h"
#include "components/forcefields/NeoHookean.h"
#include "components/forcefields/SkinMembrane.h"
#include "framework/mechanics/ReducedSystem.h"
#include "tests/unit/constraints/ConstraintTestSupport.h"

namespace sutura {
namespace {

TetMesh distortedBox(std::mt19937& rng) {
  TetMesh m = mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.04, 0.03, 0.05), {3, 3, 3});
  std::uniform_real_distribution<double> u(-0.003, 0.003);
  const auto& boundary = m.region("boundary").nodes;
  for (int n = 0; n < m.nodeCount(); ++n)
    if (!std::binary_search(boundary.begin(), boundary.end(), n))
      m.points.col(n) += Vec3(u(rng), u(rng), u(rng));
  m.validate();
  return m;
}

TEST(PatchTest, AffineBoundaryMapIsReproducedInside) {
  std::mt19937 rng(17);
  const TetMesh mesh = distortedBox(rng);
  Mat3 F;
  F << 1.2, 0.1, -0.05, 0.02, 0.9, 0.1, -0.1, 0.05, 1.1;
  const Vec3 t(0.01, -0.02, 0.005);
  const NeoHookeanTerm term(mesh, 1034.5, 9310.3);
  ConstraintSet set(mesh);
  for (int n : mesh.region("boundary").nodes) set.fix(n, F * mesh.points.col(n) + t, "patch");
  const AffineMap& map = set.build();
  ReducedSystem system({&term}, map);
  // Start from the affine map disturbed inside (the rest shape itself would invert
  // elements next to the translated boundary).
  Vector x0(3 * mesh.nodeCount());
  std::uniform_real_distribution<double> u(-0.001, 0.001);
  for (int n = 0; n < mesh.nodeCount(); ++n)
    x0.segment<3>(3 * n) = F * mesh.points.col(n) + t + Vec3(u(rng), u(rng), u(rng));
  Vector X = map.reduce(x0);
  Vector g;
  SparseMatrix H;
  Eigen::SimplicialLDLT<SparseMatrix> solver;
  double gnorm = INFINITY;
  for (int it = 0; it < 40 && gnorm > 1e-14; ++it) {
    ASSERT_TRUE(system.gradient(X, g));
    gnorm = g.norm();
    ASSERT_TRUE(system.hessian(X, H));
    solver.compute(H);
    ASSERT_EQ(solver.info(), Eigen::Success);
    const Vector dX = solver.solve(-g);
    const double e0 = system.value(X);
    double step = 1;
    while (!(system.value(X + step * dX) <= e0 + 1e-20) && step > 1e-10) step *= 0.5;
    X += step * dX;
  }
  ASSERT_LT(gnorm, 1e-14);
  const Vector x = map.apply(X);
  double worst = 0;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    worst = std::max(worst, (x.segment<3>(3 * n) - F * mesh.points.col(n) - t).norm());
  EXPECT_LT(worst, 1e-13);
}

TEST(ReducedEnergy, DerivativesMatchCentralDifferencesThroughEveryConstraint) {
  using test::ConstraintScene;
  ConstraintScene s(test::twoBoxes(0.04, 2, 3),
                    {{"FixedConstraint", {{"region", "a_zmin"}}},
                     {"PlaneConstraint", {{"name", "front"}, {"region", "a_ymin"}, {"normal", "0 1 0"}}},
                     {"PlaneConstraint",
                      {{"name", "tilted"}, {"region", "a_xmax"}, {"axisPoint", "0.04 0 0"}, {"angle", "10"}}},
                     {"StickConstraint", {{"slave", "b_zmin"}, {"master", "a_zmax"}}},
                     {"KnittingConstraint",
                      {{"slave", "b_ymax_zmax"}, {"master", "a_xmin_ymax"}, {"start", "0 0.04 0.06"}}}});
  const TetMesh& mesh = s.mesh->value;
  ConstraintSet set = s.build();
  const AffineMap& map = set.map();
  // The knitting pulls B's top edge down onto A's side (an algebra test, not a surgery):
  // the solid is A alone, so that every element stays feasible.
  const NeoHookeanTerm solid(mesh, 1034.5, 9310.3, mesh.region("a_all").tets);
  const SkinMembraneTerm skin(mesh, mesh.region("b_zmax").triangles, 28.9, 57.9);
  const GravityTerm gravity(mesh, 1000.0);
  const ChassaignacTerm layer(mesh, mesh.region("a_ymin").triangles, 500.0, 1e-3);
  ReducedSystem system({&solid, &skin, &gravity, &layer}, map);
  std::mt19937 rng(23);
  // Near the rest shape with the followers moved to their points (reduce() is a least-
  // squares fit over all nodes: far followers would drag their masters along), then
  // disturbed in reduced coordinates.
  Vector x = mesh.positions();
  for (const Condition& c : set.conditions()) {
    if (c.kind != ConditionKind::Follow || c.dropped) continue;
    Vec3 p = Vec3::Zero();
    for (int j = 0; j < c.masterCount; ++j)
      p += set.weights()[c.firstMaster + j] * x.segment<3>(3 * set.masters()[c.firstMaster + j]);
    x.segment<3>(3 * c.node) = p;
  }
  const Vector X = map.reduce(x) + test::randomVector(map.reducedSize(), rng, 0.002);
  Vector g;
  SparseMatrix H;
  ASSERT_TRUE(system.gradient(X, g));
  ASSERT_TRUE(system.hessian(X, H));
  const double h = 1e-7;
  Vector gfd(X.size());
  Eigen::MatrixXd Hfd(X.size(), X.size());
  for (int i = 0; i < X.size(); ++i) {
    Vector xp = X, xm = X, gp, gm;
    xp[i] += h;
    xm[i] -= h;
    gfd[i] = (system.value(xp) - system.value(xm)) / (2 * h);
    ASSERT_TRUE(system.gradient(xp, gp));
    ASSERT_TRUE(system.gradient(xm, gm));
    Hfd.col(i) = (gp - gm) / (2 * h);
  }
  EXPECT_LT((g - gfd).norm(), 1e-6 * g.norm());
  const Eigen::MatrixXd Hd(H);
  EXPECT_LT((Hd - Hfd).norm(), 1e-6 * Hd.norm());
  EXPECT_LT((Hd - Hd.transpose()).cwiseAbs().maxCoeff(), 1e-12 * Hd.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace sutura
