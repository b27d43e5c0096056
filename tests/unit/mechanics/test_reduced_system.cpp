// The reduced system E(X) = Ê(P X + c): value, gradient Pᵀ∇Ê and Hessian PᵀHP against
// finite differences and against the dense product, with fixed, plane and follow
// conditions, independence of the thread count, and of the kernel path (element by element or
// one element per SIMD lane).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "components/forcefields/NeoHookean.h"
#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/ReducedSystem.h"
#include "unit/forcefields/ForceFieldTestSupport.h"

namespace sutura {
namespace {

// The rest positions' unknowns of `set`, each moved by a uniform random amount in
// [-amplitude, amplitude].
Vector perturbedRest(const ConstraintSet& set, const TetMesh& mesh, unsigned seed, double amplitude) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Vector X = set.map().reduce(mesh.positions());
  for (int i = 0; i < X.size(); ++i) X[i] += u(rng);
  return X;
}

// Tetrahedra 0, step, 2 step, ... of count: a second term on part of the mesh.
std::vector<int> everyNth(int count, int step) {
  std::vector<int> tets;
  for (int t = 0; t < count; t += step) tets.push_back(t);
  return tets;
}

// Nodes on z = 0 fixed.
void fixBottom(ConstraintSet& set, const TetMesh& mesh) {
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if (mesh.points(2, n) < 1e-12) set.fix(n, mesh.points.col(n), "fix");
}

struct Fixture {
  TetMesh mesh = test::makeBox(3, 2, 2, 0.3, 0.2, 0.2);
  NeoHookeanTerm term{mesh, 1000.0, 5000.0};
  ConstraintSet set{mesh};

  Fixture() {
    const Vector rest = mesh.positions();
    for (int n = 0; n < mesh.nodeCount(); ++n) {
      const Vec3 p = mesh.points.col(n);
      if (p.x() < 1e-12)
        set.fix(n, p, "fix");  // x = 0 face fixed
      else if (p.z() < 1e-12)
        set.plane(n, Vec3(0.3, 0.1, 1.0).normalized(), 0.0, "plane");  // tilted plane
      else if (p.y() < 1e-12 && p.x() > 0.25)
        set.plane(n, Vec3(0, 1, 0), 0.0, "plane2");
    }
    // Top-layer nodes at x = 0.2, z = 0.2 follow the midpoint of two neighbours on x.
    for (int n = 0; n < mesh.nodeCount(); ++n) {
      const Vec3 p = mesh.points.col(n);
      if (std::abs(p.x() - 0.2) < 1e-12 && std::abs(p.z() - 0.2) < 1e-12) {
        int left = -1, right = -1;
        for (int m = 0; m < mesh.nodeCount(); ++m) {
          const Vec3 q = mesh.points.col(m);
          if ((q - (p + Vec3(-0.1, 0, 0))).norm() < 1e-12) left = m;
          if ((q - (p + Vec3(0.1, 0, 0))).norm() < 1e-12) right = m;
        }
        set.follow(n, {left, right}, {0.25, 0.75}, "follow");
      }
    }
    set.build();
  }
  Vector randomUnknowns(ReducedSystem& system, unsigned seed, double amplitude = 0.01) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    Vector X = set.map().reduce(mesh.positions());
    for (int i = 0; i < X.size(); ++i) X[i] += u(rng);
    EXPECT_GT(system.minJacobian(X), 0.0);
    return X;
  }
};

TEST(ReducedSystem, GradientAndHessianMatchFiniteDifferences) {
  Fixture f;
  ReducedSystem system({&f.term}, f.set.map());
  ASSERT_GT(system.size(), 10);
  const Vector X = f.randomUnknowns(system, 7);
  Vector g;
  ASSERT_TRUE(system.gradient(X, g));
  SparseMatrix H;
  ASSERT_TRUE(system.hessian(X, H));
  const double h = 1e-6;
  double gradScale = g.lpNorm<Eigen::Infinity>(), hessScale = Eigen::MatrixXd(H).lpNorm<Eigen::Infinity>();
  for (int i = 0; i < system.size(); ++i) {
    Vector Xp = X, Xm = X;
    Xp[i] += h;
    Xm[i] -= h;
    const double fd = (system.value(Xp) - system.value(Xm)) / (2 * h);
    EXPECT_NEAR(g[i], fd, 1e-6 * gradScale) << "unknown " << i;
    Vector gp, gm;
    ASSERT_TRUE(system.gradient(Xp, gp));
    ASSERT_TRUE(system.gradient(Xm, gm));
    const Vector column = (gp - gm) / (2 * h);
    for (int j = 0; j < system.size(); ++j)
      EXPECT_NEAR(H.coeff(j, i), column[j], 1e-6 * hessScale) << j << "," << i;
  }
}

TEST(ReducedSystem, EqualsTheDenseProductOfTheMap) {
  Fixture f;
  ReducedSystem system({&f.term}, f.set.map());
  const Vector X = f.randomUnknowns(system, 11);
  const Vector x = f.set.map().apply(X);
  const test::Assembled full = test::assemble(f.term, x);
  const Eigen::MatrixXd P(f.set.map().P);
  Vector g;
  SparseMatrix H;
  ASSERT_TRUE(system.gradient(X, g));
  ASSERT_TRUE(system.hessian(X, H));
  EXPECT_NEAR(system.value(X), full.value, 1e-12 * std::abs(full.value));
  const Vector gExpected = P.transpose() * full.gradient;
  const Eigen::MatrixXd hExpected = P.transpose() * full.hessian * P;
  EXPECT_LT((g - gExpected).lpNorm<Eigen::Infinity>(), 1e-10 * gExpected.lpNorm<Eigen::Infinity>());
  EXPECT_LT((Eigen::MatrixXd(H) - hExpected).lpNorm<Eigen::Infinity>(),
            1e-10 * hExpected.lpNorm<Eigen::Infinity>());
  // The pattern is symmetric and both triangles are stored.
  EXPECT_LT((Eigen::MatrixXd(H) - Eigen::MatrixXd(H).transpose()).lpNorm<Eigen::Infinity>(),
            1e-12 * hExpected.lpNorm<Eigen::Infinity>());
}

// The scatter plan has three paths (free-node blocks, selections of fixed nodes, general rows of
// P for plane and follow nodes) and one pattern shared by the terms: two overlapping terms on a
// mesh with every kind of node give the dense product, an exactly symmetric H, and a pattern
// that is exactly the pairs of unknowns sharing an element.
TEST(ReducedSystem, SeveralTermsAndEveryKindOfNodeGiveTheDenseProductAndTheExactPattern) {
  Fixture f;
  const std::vector<int> half = everyNth(f.mesh.tetCount(), 2);
  const NeoHookeanTerm second(f.mesh, 300.0, 2000.0, half);
  ReducedSystem system({&f.term, &second}, f.set.map());
  const Vector X = f.randomUnknowns(system, 5);
  const Vector x = f.set.map().apply(X);
  const test::Assembled a = test::assemble(f.term, x), b = test::assemble(second, x);
  const Eigen::MatrixXd P(f.set.map().P);
  const Eigen::MatrixXd hExpected = P.transpose() * (a.hessian + b.hessian) * P;
  const Vector gExpected = P.transpose() * (a.gradient + b.gradient);
  Vector g;
  SparseMatrix H;
  ASSERT_TRUE(system.gradient(X, g));
  ASSERT_TRUE(system.hessian(X, H));
  EXPECT_LT((g - gExpected).lpNorm<Eigen::Infinity>(), 1e-10 * gExpected.lpNorm<Eigen::Infinity>());
  const Eigen::MatrixXd dense(H);
  EXPECT_LT((dense - hExpected).lpNorm<Eigen::Infinity>(), 1e-10 * hExpected.lpNorm<Eigen::Infinity>());
  EXPECT_EQ((dense - dense.transpose()).lpNorm<Eigen::Infinity>(), 0.0);
  // Structural pattern: (i, j) stored iff some element touches both unknowns.
  const Eigen::SparseMatrix<double, Eigen::RowMajor, int> rows = f.set.map().P;
  Eigen::MatrixXi expected = Eigen::MatrixXi::Zero(system.size(), system.size());
  for (int t = 0; t < f.mesh.tetCount(); ++t) {
    std::vector<int> touched;
    for (int node : f.mesh.tets[t])
      for (int d = 0; d < 3; ++d)
        for (decltype(rows)::InnerIterator it(rows, 3 * node + d); it; ++it) touched.push_back(it.col());
    for (int i : touched)
      for (int j : touched) expected(i, j) = 1;
  }
  EXPECT_EQ(H.nonZeros(), expected.sum());
  for (int j = 0; j < H.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(H, j); it; ++it) EXPECT_EQ(expected(it.row(), j), 1);
    for (int q = H.outerIndexPtr()[j] + 1; q < H.outerIndexPtr()[j + 1]; ++q)
      EXPECT_LT(H.innerIndexPtr()[q - 1], H.innerIndexPtr()[q]) << "rows sorted in column " << j;
  }
  // A second call overwrites the values (no accumulation).
  SparseMatrix H2 = H;
  ASSERT_TRUE(system.hessian(X, H2));
  EXPECT_EQ((Eigen::MatrixXd(H2) - dense).lpNorm<Eigen::Infinity>(), 0.0);
}

#ifdef _OPENMP
// Value, gradient and Hessian of the system at X with `threads` OpenMP threads (at least
// that many; the caller's setting is restored).
struct Evaluation {
  double value = 0;
  Vector g;
  SparseMatrix H;
  bool ok = false;
};
Evaluation evaluateOnThreads(ReducedSystem& system, const Vector& X, int threads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads == 1 ? 1 : std::max(threads, before));
  Evaluation e;
  e.value = system.value(X);
  e.ok = system.gradient(X, e.g) && system.hessian(X, e.H);
  omp_set_num_threads(before);
  return e;
}
#endif

// A block of unknowns (local relaxation): hessianBlock() gives the upper triangle of the
// block's columns bitwise as hessian() does, on the rows of the block, and assembles only the
// elements around it: entries far away keep what H held.
TEST(ReducedSystem, HessianBlockGivesTheBlockBitwiseAndLeavesFarEntriesAlone) {
  const TetMesh mesh = test::makeBox(12, 12, 12, 0.1, 0.1, 0.1);
  const NeoHookeanTerm term(mesh, 1000.0, 5000.0);
  const std::vector<int> some = everyNth(mesh.tetCount(), 5);
  const NeoHookeanTerm second(mesh, 300.0, 2000.0, some);
  ConstraintSet set(mesh);
  fixBottom(set, mesh);
  set.build();
  ReducedSystem system({&term, &second}, set.map());
  Vector X = perturbedRest(set, mesh, 11, 1e-3);
  SparseMatrix full, H;
  ASSERT_TRUE(system.hessian(X, full));
  // The unknowns of the nodes near the corner (0.1, 0.1, 0.1), by their position.
  const Eigen::SparseMatrix<double, Eigen::RowMajor, int> rows = set.map().P;
  std::vector<int> block;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if ((mesh.points.col(n) - Vec3(0.1, 0.1, 0.1)).norm() < 0.02)
      for (int d = 0; d < 3; ++d)
        for (decltype(rows)::InnerIterator it(rows, 3 * n + d); it; ++it) block.push_back(int(it.col()));
  std::sort(block.begin(), block.end());
  block.erase(std::unique(block.begin(), block.end()), block.end());
  ASSERT_GT(block.size(), 10u);
  std::vector<char> inBlock(system.size(), 0);
  for (int j : block) inBlock[j] = 1;
  constexpr double kSentinel = 12345.0;
  H = full;
  std::fill(H.valuePtr(), H.valuePtr() + H.nonZeros(), kSentinel);
  ASSERT_TRUE(system.hessianBlock(X, block, H));
  long compared = 0;
  for (int j : block)
    for (SparseMatrix::InnerIterator e(H, j); e; ++e)
      if (e.row() <= j && inBlock[e.row()]) {
        EXPECT_EQ(e.value(), full.coeff(e.row(), j)) << "(" << e.row() << ", " << j << ")";
        ++compared;
      }
  EXPECT_GT(compared, long(block.size()));
  // The column of an unknown far from it, at (0, 0, 0.05), is not touched.
  int far = -1;
  for (int n = 0; n < mesh.nodeCount() && far < 0; ++n)
    if ((mesh.points.col(n) - Vec3(0.0, 0.0, 0.05)).norm() < 1e-12)
      for (decltype(rows)::InnerIterator it(rows, 3 * n); it; ++it) far = int(it.col());
  ASSERT_GE(far, 0);
  for (SparseMatrix::InnerIterator e(H, far); e; ++e) EXPECT_EQ(e.value(), kSentinel) << "row " << e.row();
}

TEST(ReducedSystem, InfeasibleConfigurationIsInfinityNotNaN) {
  Fixture f;
  ReducedSystem system({&f.term}, f.set.map());
  Vector X = f.set.map().reduce(f.mesh.positions());
  X *= -1.0;  // mirrors the free part of the mesh through the origin: elements invert
  EXPECT_EQ(system.value(X), std::numeric_limits<double>::infinity());
  Vector g;
  EXPECT_FALSE(system.gradient(X, g));
  SparseMatrix H;
  EXPECT_FALSE(system.hessian(X, H));
  EXPECT_LE(system.minJacobian(X), 0.0);
}

TEST(ReducedSystem, ResultsDoNotDependOnTheThreadCount) {
#ifdef _OPENMP
  // Large enough for several blocks of elements (several colours) and for the threaded path.
  const TetMesh mesh = test::makeBox(12, 12, 12, 0.1, 0.1, 0.1);
  const NeoHookeanTerm term(mesh, 1000.0, 5000.0);
  ConstraintSet set(mesh);
  fixBottom(set, mesh);
  set.build();
  ReducedSystem system({&term}, set.map());
  Vector X = perturbedRest(set, mesh, 3, 1e-3);
  ASSERT_GT(system.minJacobian(X), 0.0);
  const Evaluation one = evaluateOnThreads(system, X, 1), two = evaluateOnThreads(system, X, 2);
  EXPECT_EQ(one.value, two.value);
  EXPECT_EQ((one.g - two.g).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ((Eigen::MatrixXd(one.H) - Eigen::MatrixXd(two.H)).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_GT(system.colourCount(), 1);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

// The same with every kind of node (fixed, on tilted and axis planes, following two masters),
// a term large enough for the threaded path and a small one: on one thread the blocks run in
// their serial order, on two by colours, and every value must have the same bits.
TEST(ReducedSystem, EveryKindOfNodeGivesTheSameBitsOnOneAndTwoThreads) {
#ifdef _OPENMP
  const TetMesh mesh = test::makeBox(12, 12, 12, 0.1, 0.1, 0.1);
  const NeoHookeanTerm term(mesh, 1000.0, 5000.0);
  const std::vector<int> some = everyNth(mesh.tetCount(), 7);
  const NeoHookeanTerm small(mesh, 300.0, 2000.0, some);
  ConstraintSet set(mesh);
  const double h = 0.1 / 12;
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    const Vec3 p = mesh.points.col(n);
    if (p.z() < 1e-12)
      set.fix(n, p, "fix");
    else if (p.x() < 1e-12)
      set.plane(n, Vec3(1.0, 0.2, 0.1).normalized(), Vec3(1.0, 0.2, 0.1).normalized().dot(p), "tilted");
    else if (p.y() < 1e-12)
      set.plane(n, Vec3(0, 1, 0), 0.0, "plane");
  }
  // Interior nodes of the top layer with odd x index follow their two neighbours on x.
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    const Vec3 p = mesh.points.col(n);
    const int ix = static_cast<int>(std::lround(p.x() / h));
    if (std::abs(p.z() - 0.1) > 1e-12 || ix % 2 == 0 || ix == 12 || p.y() < 1e-12) continue;
    int left = -1, right = -1;
    for (int m = 0; m < mesh.nodeCount(); ++m) {
      const Vec3 q = mesh.points.col(m);
      if ((q - (p - Vec3(h, 0, 0))).norm() < 1e-9) left = m;
      if ((q - (p + Vec3(h, 0, 0))).norm() < 1e-9) right = m;
    }
    ASSERT_GE(left, 0);
    ASSERT_GE(right, 0);
    set.follow(n, {left, right}, {0.4, 0.6}, "follow");
  }
  set.build();
  ReducedSystem system({&term, &small}, set.map());
  Vector X = perturbedRest(set, mesh, 11, 1e-4);
  ASSERT_GT(system.minJacobian(X), 0.0);
  const Evaluation one = evaluateOnThreads(system, X, 1), two = evaluateOnThreads(system, X, 2);
  ASSERT_TRUE(one.ok && two.ok);
  EXPECT_EQ(one.value, two.value);
  EXPECT_EQ((one.g - two.g).lpNorm<Eigen::Infinity>(), 0.0);
  ASSERT_EQ(one.H.nonZeros(), two.H.nonZeros());
  for (Eigen::Index q = 0; q < one.H.nonZeros(); ++q) {
    ASSERT_EQ(one.H.innerIndexPtr()[q], two.H.innerIndexPtr()[q]);
    ASSERT_EQ(one.H.valuePtr()[q], two.H.valuePtr()[q]) << "entry " << q;
  }
  EXPECT_GT(system.colourCount(), 1);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

// A term without its lane kernel: the assembly then takes the element-by-element path, and
// evaluateLanes is EnergyTerm's default.
class ElementByElement : public EnergyTerm {
 public:
  explicit ElementByElement(const EnergyTerm& term) : term_(term) {}
  std::string label() const override { return term_.label(); }
  int nodesPerElement() const override { return term_.nodesPerElement(); }
  int elementCount() const override { return term_.elementCount(); }
  const int* elementNodes(int e) const override { return term_.elementNodes(e); }
  bool evaluateElement(int e, const double* xe, double& value, double* grad, double* hess) const override {
    return term_.evaluateElement(e, xe, value, grad, hess);
  }
  bool projectElementHessian(int e, const double* xe, double* hess) const override {
    return term_.projectElementHessian(e, xe, hess);
  }

 private:
  const EnergyTerm& term_;
};

void expectSameBits(const Evaluation& a, const Evaluation& b) {
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(std::memcmp(&a.value, &b.value, sizeof a.value), 0);
  ASSERT_EQ(a.g.size(), b.g.size());
  EXPECT_EQ(std::memcmp(a.g.data(), b.g.data(), sizeof(double) * a.g.size()), 0);
  ASSERT_EQ(a.H.nonZeros(), b.H.nonZeros());
  for (Eigen::Index q = 0; q < a.H.nonZeros(); ++q) {
    ASSERT_EQ(a.H.innerIndexPtr()[q], b.H.innerIndexPtr()[q]);
    ASSERT_EQ(std::memcmp(a.H.valuePtr() + q, b.H.valuePtr() + q, sizeof(double)), 0) << "entry " << q;
  }
}

// The neo-Hookean term assembled through its lane kernel and element by element gives the
// same bits: value, gradient and Hessian, with every kind of node (fixed, planes, follow), a
// term whose element count is not a multiple of the lane count, the element-wise projection
// on, and on one and two threads.
TEST(ReducedSystem, LaneKernelAndElementKernelAssembleTheSameBits) {
#ifdef _OPENMP
  Fixture f;
  const std::vector<int> some = everyNth(f.mesh.tetCount(), 7);
  const NeoHookeanTerm small(f.mesh, 300.0, 2000.0, some);
  ASSERT_NE(small.elementCount() % EnergyTerm::kLanes, 0);
  ASSERT_TRUE(f.term.hasLaneKernel());
  const ElementByElement termByElement(f.term), smallByElement(small);
  ASSERT_FALSE(termByElement.hasLaneKernel());
  ReducedSystem lanes({&f.term, &small}, f.set.map());
  ReducedSystem elements({&termByElement, &smallByElement}, f.set.map());
  const Vector X = f.randomUnknowns(lanes, 17, 0.03);
  for (const bool project : {false, true}) {
    ASSERT_TRUE(lanes.setHessianProjection(project));
    ASSERT_TRUE(elements.setHessianProjection(project));
    for (int threads : {1, 2}) {
      SCOPED_TRACE(testing::Message() << "projection " << project << ", threads " << threads);
      expectSameBits(evaluateOnThreads(lanes, X, threads), evaluateOnThreads(elements, X, threads));
    }
    if (project) {
      EXPECT_GT(lanes.projectedElements(), 0);
    }
  }
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

// EnergyTerm's default evaluateLanes (element by element, interleaved) gives the lane kernel's
// bits, and fails the group when one of its elements is infeasible.
TEST(ReducedSystem, DefaultLaneEvaluationInterleavesTheElementKernel) {
  Fixture f;
  const ElementByElement byElement(f.term);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  Vector x = f.mesh.positions();
  for (int i = 0; i < x.size(); ++i) x[i] += u(rng);
  constexpr int L = EnergyTerm::kLanes;
  for (int count = 1; count <= L; ++count) {
    std::vector<double> xl(12 * L), va(L), vb(L), ga(12 * L), gb(12 * L), ha(144 * L), hb(144 * L);
    for (int l = 0; l < L; ++l) {
      const int* nodes = f.term.elementNodes(3 + std::min(l, count - 1));
      for (int a = 0; a < 4; ++a)
        for (int d = 0; d < 3; ++d) xl[(3 * a + d) * L + l] = x[3 * nodes[a] + d];
    }
    ASSERT_TRUE(f.term.evaluateLanes(3, count, xl.data(), va.data(), ga.data(), ha.data()));
    ASSERT_TRUE(byElement.evaluateLanes(3, count, xl.data(), vb.data(), gb.data(), hb.data()));
    for (int l = 0; l < count; ++l) {
      EXPECT_EQ(std::memcmp(&va[l], &vb[l], sizeof(double)), 0);
      for (int i = 0; i < 12; ++i) EXPECT_EQ(std::memcmp(&ga[i * L + l], &gb[i * L + l], sizeof(double)), 0);
      for (int i = 0; i < 144; ++i) EXPECT_EQ(std::memcmp(&ha[i * L + l], &hb[i * L + l], sizeof(double)), 0);
    }
    xl[(count - 1)] = NAN;  // coordinate 0 of the last element
    EXPECT_FALSE(byElement.evaluateLanes(3, count, xl.data(), vb.data(), gb.data(), hb.data()));
    EXPECT_FALSE(f.term.evaluateLanes(3, count, xl.data(), va.data(), ga.data(), ha.data()));
  }
}

}  // namespace
}  // namespace sutura
