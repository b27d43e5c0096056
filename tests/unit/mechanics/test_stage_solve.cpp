// solveStage without a scene: the mechanics layer solves a stage from its pieces (terms,
// conditions, a minimiser, a guess) and reports through the callbacks it is given.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "components/forcefields/Gravity.h"
#include "components/forcefields/NeoHookean.h"
#include "components/solvers/KinsolNewtonMinimizer.h"
#include "framework/mechanics/StageSolve.h"
#include "framework/mechanics/mesh/BoxMesh.h"

namespace sutura {
namespace {

struct Block {
  TetMesh mesh = mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.02, 0.02, 0.02), {2, 2, 2});
  NeoHookeanTerm elastic{mesh, 1034.5, 9310.3};
  GravityTerm gravity{mesh, 1000.0};
  ConstraintSet constraints{mesh};
  KinsolNewtonMinimizer minimizer;

  StageProblem problem(const Vector& guess) {
    StageProblem p;
    p.rest = &mesh;
    p.terms = {&elastic, &gravity};
    p.termComponents = {"/stage/tissue", "/stage/gravity"};
    p.constraints = &constraints;
    p.minimizer = &minimizer;
    p.solverName = "TestSolver";
    p.guess = guess;
    return p;
  }
};

TEST(StageSolve, SolvesFromItsPiecesAndReportsThroughCallbacks) {
  Block b;
  b.constraints.fixAt(b.mesh.region("zmin").nodes, b.mesh.positions(), "base");
  // A fix of higher priority on one node of the base: the base's fix is dropped there, said in a note.
  b.constraints.setPrecedence("pin", 1);
  const int corner = b.mesh.region("zmin").nodes.front();
  b.constraints.fix(corner, b.mesh.points.col(corner) + Vec3(0, 0, 1e-3), "pin");
  std::vector<std::string> notes;
  int iterations = 0;
  StageReporting reporting;
  reporting.info = [&](const std::string& note) { notes.push_back(note); };
  reporting.iteration = [&](const IterationRecord&) { ++iterations; };

  const StageSolution s = solveStage(b.problem(b.mesh.positions()), reporting);
  EXPECT_TRUE(s.results.solve.converged) << s.results.solve.message;
  EXPECT_GT(iterations, 0);
  ASSERT_FALSE(notes.empty());
  EXPECT_EQ(notes, s.results.constraintNotes);
  ASSERT_EQ(s.results.energies.size(), 2u);
  EXPECT_EQ(s.results.energies[0].component, "/stage/tissue");
  EXPECT_EQ(s.results.energies[1].label, "Gravity");
  ASSERT_EQ(static_cast<int>(s.positions.size()), 3 * b.mesh.nodeCount());
  double sag = 0;
  for (int n = 0; n < b.mesh.nodeCount(); ++n) sag += s.positions[3 * n + 2] - b.mesh.points(2, n);
  EXPECT_LT(sag, 0);  // gravity pulls along -z
  EXPECT_EQ(static_cast<int>(s.results.tetJacobian.size()), b.mesh.tetCount());
  EXPECT_GT(s.results.minJacobian, 0);
  EXPECT_LT(s.results.constraints.maxResidual, 1e-9);
}

TEST(StageSolve, RefusesAnInvertedStartWithoutCallingTheMinimiser) {
  Block b;
  b.constraints.fixAt(b.mesh.region("zmin").nodes, b.mesh.positions(), "base");
  Vector guess = b.mesh.positions();
  for (int n = 0; n < b.mesh.nodeCount(); ++n) guess[3 * n + 2] = -guess[3 * n + 2];  // mirrored: inverted
  for (int n : b.mesh.region("zmin").nodes) guess[3 * n + 2] = 0;
  int iterations = 0;
  StageReporting reporting;
  reporting.iteration = [&](const IterationRecord&) { ++iterations; };
  const StageSolution s = solveStage(b.problem(guess), reporting);
  EXPECT_FALSE(s.results.solve.converged);
  EXPECT_EQ(s.results.solve.solver, "TestSolver");
  EXPECT_NE(s.results.solve.message.find("inverts elements"), std::string::npos) << s.results.solve.message;
  EXPECT_EQ(iterations, 0);
}

}  // namespace
}  // namespace sutura
