// NewtonStepSolver: direct solves, CG on a reused factorisation (same steps, fewer
// factorisations; refactorising when the old factor no longer preconditions well), and the
// shift of indefinite Hessians.
#include <gtest/gtest.h>

#include <Eigen/SparseLU>

#include "components/solvers/NewtonStepSolver.h"
#include "tests/unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

Vector exactSolve(const SparseMatrix& A, const Vector& b) {
  Eigen::SparseLU<SparseMatrix> lu(A);
  return lu.solve(b);
}

// The grid matrix with each spring's stiffness scaled by 1 + amplitude sin(...): a "next
// Newton iteration" of the same pattern.
SparseMatrix perturbed(const SparseMatrix& A, double amplitude) {
  SparseMatrix B = A;
  for (int k = 0; k < B.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(B, k); it; ++it)
      if (it.row() != it.col()) it.valueRef() *= 1 + amplitude * std::sin(0.9 * (it.row() + it.col()));
  // Keep the rows diagonally dominant (SPD): diagonal = -sum of the off-diagonal + 1.
  for (int k = 0; k < B.outerSize(); ++k) {
    double off = 0;
    for (SparseMatrix::InnerIterator it(B, k); it; ++it)
      if (it.row() != it.col()) off -= it.value();
    B.coeffRef(k, k) = off + 1.0;
  }
  return B;
}

TEST(NewtonStepSolver, DirectSolveIsExact) {
  const SparseMatrix A = test::gridMatrix(12, 9, 1.0);
  const Vector b = test::smoothVector(A.rows(), 2.0);
  for (LinearSolverKind kind : {LinearSolverKind::Cholmod, LinearSolverKind::Klu, LinearSolverKind::Ldlt}) {
    NewtonStepOptions o;
    o.kind = kind;
    NewtonStepSolver s(o);
    Vector p;
    ASSERT_TRUE(s.setHessian(A));
    ASSERT_TRUE(s.solve(b, p));
    EXPECT_LT((A * p - b).norm(), 1e-12 * b.norm()) << toString(kind);
    EXPECT_EQ(s.statistics().factorizations, 1);
    EXPECT_EQ(s.statistics().krylovSolves, 0);
  }
}

TEST(NewtonStepSolver, ReusedFactorisationGivesTheSameStepsWithOneFactorisation) {
  NewtonStepOptions o;
  o.reuseFactorization = true;
  o.inexact = false;
  NewtonStepSolver s(o);
  const SparseMatrix A0 = perturbed(test::gridMatrix(20, 15, 0.0), 0.0);
  const Vector b = test::smoothVector(A0.rows(), 1.0);
  Vector p;
  ASSERT_TRUE(s.setHessian(A0));
  ASSERT_TRUE(s.solve(b, p));
  EXPECT_EQ(s.statistics().factorizations, 1);
  // Three further "iterations" whose Hessians drift by up to 10 %.
  for (int k = 1; k <= 3; ++k) {
    const SparseMatrix A = perturbed(test::gridMatrix(20, 15, 0.0), 0.03 * k);
    ASSERT_TRUE(s.setHessian(A));
    ASSERT_TRUE(s.solve(b, p));
    const Vector exact = exactSolve(A, b);
    EXPECT_LT((p - exact).norm(), 1e-8 * exact.norm()) << "iteration " << k;
  }
  EXPECT_EQ(s.statistics().factorizations, 1);
  EXPECT_EQ(s.statistics().krylovSolves, 3);
  EXPECT_GT(s.statistics().krylovIterations, 3);
}

// absoluteTolerance: CG stops as soon as |H p - b|_inf is at most it, before its relative
// tolerance; without it the same solve goes on to the relative tolerance.
TEST(NewtonStepSolver, ReusedFactorisationStopsAtTheAbsoluteTolerance) {
  const SparseMatrix A0 = perturbed(test::gridMatrix(20, 15, 0.0), 0.0);
  const SparseMatrix A1 = perturbed(test::gridMatrix(20, 15, 0.0), 0.09);
  const Vector b = test::smoothVector(A0.rows(), 1.0);
  const double absolute = 1e-4 * b.lpNorm<Eigen::Infinity>();
  long iterations[2] = {0, 0};
  for (int withAbsolute = 0; withAbsolute < 2; ++withAbsolute) {
    NewtonStepOptions o;
    o.reuseFactorization = true;
    o.inexact = false;  // relative tolerance krylovTolerance = 1e-10
    o.absoluteTolerance = withAbsolute ? absolute : 0.0;
    NewtonStepSolver s(o);
    Vector p;
    ASSERT_TRUE(s.setHessian(A0));
    ASSERT_TRUE(s.solve(b, p));
    ASSERT_TRUE(s.setHessian(A1));
    ASSERT_TRUE(s.solve(b, p));
    EXPECT_EQ(s.statistics().factorizations, 1);
    EXPECT_EQ(s.statistics().krylovSolves, 1);
    const double residual = (A1 * p - b).lpNorm<Eigen::Infinity>();
    if (withAbsolute)
      EXPECT_LE(residual, absolute * (1 + 1e-12));
    else
      EXPECT_LT((A1 * p - b).norm(), 1e-9 * b.norm());
    iterations[withAbsolute] = s.statistics().krylovIterations;
  }
  EXPECT_LT(iterations[1], iterations[0]);
}

TEST(NewtonStepSolver, RefactorisesWhenTheOldFactorNoLongerPreconditions) {
  NewtonStepOptions o;
  o.reuseFactorization = true;
  o.inexact = false;
  o.maxKrylovIterations = 5;
  NewtonStepSolver s(o);
  const SparseMatrix A0 = test::gridMatrix(30, 20, 1.0, 100.0);
  const Vector b = test::smoothVector(A0.rows(), 1.0);
  Vector p;
  ASSERT_TRUE(s.setHessian(A0));
  ASSERT_TRUE(s.solve(b, p));
  // A very different matrix: the stiffness pattern changed by 10x in places.
  const SparseMatrix A1 = perturbed(test::gridMatrix(30, 20, 1.0, 100.0), 0.9);
  ASSERT_TRUE(s.setHessian(A1));
  ASSERT_TRUE(s.solve(b, p));
  EXPECT_EQ(s.statistics().factorizations, 2);
  const Vector exact = exactSolve(A1, b);
  EXPECT_LT((p - exact).norm(), 1e-10 * exact.norm());
}

TEST(NewtonStepSolver, ShiftsAnIndefiniteHessianIntoADescentStep) {
  const SparseMatrix A = test::gridMatrix(10, 10, -30.0);  // grid Laplacian minus 30 I: indefinite
  const Vector b = test::smoothVector(A.rows(), 1.0);      // b = -grad E
  for (bool reuse : {false, true}) {
    NewtonStepOptions o;
    o.shiftIndefinite = true;
    o.reuseFactorization = reuse;
    o.inexact = false;
    NewtonStepSolver s(o);
    Vector p;
    if (reuse) {  // first a positive definite Hessian, so that CG meets the indefinite one
      const SparseMatrix spd = test::gridMatrix(10, 10, 1.0);
      ASSERT_TRUE(s.setHessian(spd));
      ASSERT_TRUE(s.solve(b, p));
    }
    ASSERT_TRUE(s.setHessian(A));
    ASSERT_TRUE(s.solve(b, p));
    EXPECT_GT(b.dot(p), 0) << "a descent direction of E: grad E . p < 0";
    EXPECT_GE(s.statistics().shiftedFactorizations, 1);
    EXPECT_GT(s.statistics().largestShift, 0);
    // p solves the shifted system H + tau diag|H| for the tau in use.
    EXPECT_GT(s.shift(), 0);
    SparseMatrix shifted = A;
    for (int i = 0; i < A.rows(); ++i) shifted.coeffRef(i, i) += s.shift() * std::abs(A.coeff(i, i));
    EXPECT_LT((shifted * p - b).norm(), 1e-10 * b.norm()) << "reuse " << reuse;
  }
}

TEST(NewtonStepSolver, InexactStepsFollowTheResidual) {
  // eta = min(1e-3, |b| / |b_first|): a right-hand side 1e-5 of the first one is solved to
  // 1e-5 relative, the first ones to 1e-3.
  NewtonStepOptions o;
  o.reuseFactorization = true;
  NewtonStepSolver s(o);
  const Vector b = test::smoothVector(600, 1.0);
  Vector p;
  ASSERT_TRUE(s.setHessian(perturbed(test::gridMatrix(30, 20, 0.0), 0.0)));
  ASSERT_TRUE(s.solve(b, p));  // direct
  const SparseMatrix A1 = perturbed(test::gridMatrix(30, 20, 0.0), 0.2);
  ASSERT_TRUE(s.setHessian(A1));
  ASSERT_TRUE(s.solve(b, p));
  const double r1 = (A1 * p - b).norm() / b.norm();
  EXPECT_LE(r1, 1e-3);
  const long iterationsAtFirst = s.statistics().krylovIterations;
  ASSERT_TRUE(s.setHessian(A1));
  ASSERT_TRUE(s.solve(1e-5 * b, p));
  EXPECT_LE((A1 * p - 1e-5 * b).norm() / (1e-5 * b.norm()), 1e-5);
  EXPECT_GT(s.statistics().krylovIterations - iterationsAtFirst, iterationsAtFirst - 0)
      << "tighter: more iterations";
  EXPECT_EQ(s.statistics().factorizations, 1);
}

// A reused factorisation that has just shifted an indefinite grid Hessian (shift() > 0),
// and a positive definite Hessian of the same pattern for the next systems.
class NewtonStepSolverAfterAShift : public ::testing::Test {
 protected:
  static NewtonStepOptions shifting() {
    NewtonStepOptions o;
    o.shiftIndefinite = true;
    o.reuseFactorization = true;
    o.inexact = false;
    return o;
  }
  void SetUp() override {
    ASSERT_TRUE(s.setHessian(test::gridMatrix(10, 10, -30.0)));
    ASSERT_TRUE(s.solve(b, p));
    ASSERT_GE(s.shift(), 1e-2);
  }
  NewtonStepSolver s{shifting()};
  const Vector b = test::smoothVector(100, 1.0);
  Vector p;
  const SparseMatrix spd = test::gridMatrix(10, 10, 1.0);
};

TEST_F(NewtonStepSolverAfterAShift, ReusedShiftIsLoweredByCgWithoutFactorising) {
  // The next Hessian, positive definite, is solved by CG with a decade less shift, without
  // a new factorisation.
  const double first = s.shift();
  const long factorizations = s.statistics().factorizations;
  ASSERT_TRUE(s.setHessian(spd));
  ASSERT_TRUE(s.solve(b, p));
  EXPECT_EQ(s.statistics().factorizations, factorizations);
  EXPECT_DOUBLE_EQ(s.shift(), 0.1 * first);
  SparseMatrix shifted = spd;
  for (int i = 0; i < spd.rows(); ++i) shifted.coeffRef(i, i) += s.shift() * std::abs(spd.coeff(i, i));
  EXPECT_LT((shifted * p - b).norm(), 1e-9 * b.norm());
}

TEST_F(NewtonStepSolverAfterAShift, ShiftDecaysByDecadesToTheSmallestRungThenToNone) {
  // Positive definite Hessians are tried a decade less shifted each time, down to the
  // ladder's smallest rung (1e-4) and then unshifted: never a shift below 1e-4, which the
  // decades, products of 0.1 and 10, would otherwise round to.
  std::vector<double> shifts;
  for (int k = 0; k < 12 && s.shift() > 0; ++k) {
    ASSERT_TRUE(s.setHessian(spd));
    ASSERT_TRUE(s.solve(b, p));
    shifts.push_back(s.shift());
  }
  ASSERT_GE(shifts.size(), 2u);
  EXPECT_EQ(shifts.back(), 0.0) << "the shift never went to zero";
  for (double tau : shifts)
    EXPECT_TRUE(tau == 0 || tau >= 1e-4 * (1 - 1e-12)) << "a shift below the smallest rung: " << tau;
  EXPECT_NEAR(shifts[shifts.size() - 2], 1e-4, 1e-16) << "the last shifted try is the smallest rung";
}

TEST(NewtonStepSolver, WithoutShiftAnIndefiniteHessianGoesToKluAndSaysSo) {
  const SparseMatrix A = test::gridMatrix(10, 10, -30.0);
  const Vector b = test::smoothVector(A.rows(), 1.0);
  NewtonStepSolver s(NewtonStepOptions{});
  Vector p;
  ASSERT_TRUE(s.setHessian(A));
  ASSERT_TRUE(s.solve(b, p));
  EXPECT_LT((A * p - b).norm(), 1e-10 * b.norm());
  EXPECT_NE(s.fallbackNote().find("KLU"), std::string::npos);
}

}  // namespace
}  // namespace sutura
