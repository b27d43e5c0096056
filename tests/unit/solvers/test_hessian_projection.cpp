// KinsolSolver's hessian option (exact, projected, hybrid): only the Newton matrix changes,
// so every choice converges to the same equilibrium at the same tolerance. The problem: a
// soft block clamped at one end and bent by gravity, with a skin membrane on its lower face,
// which the bending compresses (a compressed membrane has an indefinite Hessian).
#include <gtest/gtest.h>

#include "components/forcefields/Gravity.h"
#include "components/forcefields/NeoHookean.h"
#include "components/forcefields/SkinMembrane.h"
#include "components/solvers/KinsolNewtonMinimizer.h"
#include "framework/base/Error.h"
#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/ReducedSystem.h"
#include "framework/mechanics/mesh/BoxMesh.h"

namespace sutura {
namespace {

struct SkinnedCantilever {
  TetMesh mesh = mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.08, 0.03, 0.02), {8, 3, 2});
  NeoHookeanTerm tissue{mesh, 1034.5, 9310.3};
  SkinMembraneTerm skin{mesh, mesh.region("zmin").triangles, 28.9, 57.9};
  GravityTerm gravity{mesh, 1000.0, Vec3(0, 0, -9.81)};
  AffineMap map;
  std::unique_ptr<ReducedSystem> system;
  SkinnedCantilever() {
    ConstraintSet constraints(mesh);
    constraints.fixAt(mesh.region("xmin").nodes, mesh.positions(), "clamp");
    map = constraints.build();
    system = std::make_unique<ReducedSystem>(std::vector<const EnergyTerm*>{&tissue, &skin, &gravity}, map);
  }
  SolveReport solve(NewtonHessian hessian, Vector& X, std::vector<std::string> terms = {}) {
    KinsolOptions o;
    o.strategy = KinsolStrategy::Energy;
    o.hessian = hessian;
    o.projectedTerms = std::move(terms);
    o.stop.residualTolerance = 1e-9;
    X = map.reduce(mesh.positions());
    return KinsolNewtonMinimizer(o).minimize(*system, X, {});
  }
};

TEST(HessianProjection, EveryChoiceConvergesToTheSameEquilibrium) {
  SkinnedCantilever c;
  Vector exact, projected, membrane, hybrid, fallback;
  const SolveReport e = c.solve(NewtonHessian::Exact, exact);
  ASSERT_TRUE(e.converged) << e.message;
  const SolveReport p = c.solve(NewtonHessian::Projected, projected);
  const SolveReport m = c.solve(NewtonHessian::Projected, membrane, {"SkinMembrane"});
  // The skin is compressed: at the last Hessian of that solve (at the equilibrium) some
  // membrane elements had an indefinite Hessian.
  EXPECT_GT(c.system->projectedElements(), 0);
  const SolveReport h = c.solve(NewtonHessian::Hybrid, hybrid);
  const SolveReport f = c.solve(NewtonHessian::Fallback, fallback);
  for (const SolveReport* r : {&p, &m, &h}) {
    ASSERT_TRUE(r->converged) << r->message;
    EXPECT_NE(r->message.find("projected onto PSD"), std::string::npos) << r->message;
    EXPECT_LE(r->residualNorm, 1e-9);
  }
  ASSERT_TRUE(f.converged) << f.message;
  EXPECT_NE(f.message.find("Hessian fallback"), std::string::npos) << f.message;
  // The same equilibrium: displacements agree far below their size.
  const double size = (c.map.apply(exact) - c.mesh.positions()).cwiseAbs().maxCoeff();
  ASSERT_GT(size, 1e-3);  // a real deflection (m)
  for (const Vector* X : {&projected, &membrane, &hybrid, &fallback})
    EXPECT_LT((c.map.apply(*X) - c.map.apply(exact)).cwiseAbs().maxCoeff(), 1e-8 * size);
  // The matrix changed, so did the path.
  EXPECT_NE(p.factorizations + 1000L * p.iterations, e.factorizations + 1000L * e.iterations);
  // The problem's Hessian is exact again after a projected solve.
  SparseMatrix H;
  ASSERT_TRUE(c.system->hessian(exact, H));
  EXPECT_EQ(c.system->projectedElements(), 0);
}

// A projectedTerms label that names no energy term would project nothing and leave the
// exact Hessian: refused, naming the field, the label and the labels there are.
TEST(HessianProjection, AnUnknownTermLabelIsRefused) {
  SkinnedCantilever c;
  Vector X;
  try {
    c.solve(NewtonHessian::Projected, X, {"SkinMembrane", "Skinmembrane"});
    FAIL() << "an unknown label was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("projectedTerms"), std::string::npos) << m;
    EXPECT_NE(m.find("'Skinmembrane'"), std::string::npos) << m;
    EXPECT_NE(m.find("SkinMembrane"), std::string::npos) << m;
  }
  // Known labels still solve.
  EXPECT_TRUE(c.solve(NewtonHessian::Projected, X, {"SkinMembrane"}).converged);
}

}  // namespace
}  // namespace sutura
