// InterpolatedGuess (components/mechanics/InterpolatedGuess.h): a stage's first guess from
// another stage's solution on a coarser mesh of the same body.
//   - an affine displacement is reproduced exactly at the finer mesh's nodes;
//   - a block under gravity started from its coarse solution ends at the same equilibrium
//     as from rest, in fewer Newton iterations;
//   - a source from a later stage, and a mesh that is not of the same body, are refused
//     with messages naming the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "components/mechanics/InterpolatedGuess.h"
#include "framework/core/Node.h"
#include "framework/core/SceneLoader.h"
#include "framework/stage/MechanicalState.h"
#include "tests/support/InitError.h"

namespace sutura {
namespace fs = std::filesystem;
namespace {

// The block, `divisions` per side, under gravity with its base fixed: stage `name`.
std::string blockStage(const std::string& name, const std::string& mesh, const std::string& stateAttributes) {
  return "\n  <Node name=\"" + name + "\">" + R"(
    <NeoHookean mesh="@/)" +
         mesh + R"(" youngModulus="3000" poissonRatio="0.45"/>
    <Gravity mesh="@/)" +
         mesh + R"(" density="1000" acceleration="0 -9.81 -9.81"/>
    <FixedConstraint mesh="@/)" +
         mesh + R"(" region="zmin"/>)" + stateAttributes + R"(
    <KinsolSolver/>
  </Node>)";
}

const std::string kMeshes = R"(<Scene>
  <BoxGenerator name="coarse" size="0.04 0.04 0.08" divisions="2 2 4"/>
  <BoxGenerator name="fine" size="0.04 0.04 0.08" divisions="4 4 8"/>)";

// The coarse stage, then the fine one started from it by an InterpolatedGuess.
std::string coarseThenFine() {
  return kMeshes + blockStage("coarseStage", "coarse", R"(
    <MechanicalState name="state" mesh="@/coarse"/>)") +
         blockStage("fineStage", "fine", R"(
    <InterpolatedGuess name="guess" source="@/coarseStage/state"/>
    <MechanicalState name="state" mesh="@/fine" initialGuess="@guess"/>)") +
         "\n</Scene>";
}

struct Solved {
  double energy = 0;
  int iterations = 0;
  bool converged = false;
};

Solved solveFine(const std::string& xml, const std::string& stage) {
  const fs::path dir =
      fs::temp_directory_path() / ("sutura_interpolated_guess_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto scene = loadSceneFromString(xml, "guess.xml");
  scene->linkAndInit();
  RunContext context(dir, scene->messages());
  scene->run(context);
  const MechanicalState& s = *scene->root().child(stage)->findComponent<MechanicalState>().front();
  std::error_code ec;
  fs::remove_all(dir, ec);
  return {s.results().totalEnergy, s.results().solve.iterations, s.converged()};
}

std::string initError(const std::string& xml) { return test::initError(xml, "guess.xml"); }

TEST(InterpolatedGuess, ReproducesAnAffineDisplacementExactly) {
  const std::string xml = kMeshes + blockStage("coarseStage", "coarse", R"(
    <MechanicalState name="state" mesh="@/coarse"/>)") +
                          R"(
  <InterpolatedGuess name="guess" source="@/coarseStage/state"/>
</Scene>)";
  auto scene = loadSceneFromString(xml, "guess.xml");
  scene->linkAndInit();
  auto& state = *scene->root().child("coarseStage")->findComponent<MechanicalState>().front();
  const TetMesh coarse = state.mesh();
  Eigen::Matrix3d A;
  A << 0.1, -0.2, 0.05, 0.03, 0.15, -0.1, 0.2, 0.0, -0.05;
  const Eigen::Vector3d b(0.01, -0.02, 0.005);
  auto affine = [&](const TetMesh& m) {
    Vector x(3 * m.nodeCount());
    for (int n = 0; n < m.nodeCount(); ++n) x.segment<3>(3 * n) = m.points.col(n) + A * m.points.col(n) + b;
    return x;
  };
  StageResults results;
  results.solve.converged = true;
  state.setRest(coarse);
  state.setSolution(affine(coarse), results);
  const auto* guess = dynamic_cast<InterpolatedGuess*>(scene->root().component("guess"));
  ASSERT_NE(guess, nullptr);
  const TetMesh& fine = dynamic_cast<MeshProvider*>(scene->root().component("fine"))->mesh();
  const Vector x = guess->initialPositions(fine);
  EXPECT_LT((x - affine(fine)).lpNorm<Eigen::Infinity>(), 1e-15);
}

TEST(InterpolatedGuess, AFineStageFromACoarseSolutionEndsAtTheSameEquilibriumInFewerIterations) {
  const std::string coarse = blockStage("coarseStage", "coarse", R"(
    <MechanicalState name="state" mesh="@/coarse"/>)");
  const Solved fromRest = solveFine(kMeshes + coarse + blockStage("fineStage", "fine", R"(
    <MechanicalState name="state" mesh="@/fine"/>)") +
                                        "\n</Scene>",
                                    "fineStage");
  const Solved fromCoarse = solveFine(coarseThenFine(), "fineStage");
  ASSERT_TRUE(fromRest.converged);
  ASSERT_TRUE(fromCoarse.converged);
  EXPECT_NEAR(fromCoarse.energy, fromRest.energy, 1e-10 * std::abs(fromRest.energy));
  EXPECT_LT(fromCoarse.iterations, fromRest.iterations);
}

TEST(InterpolatedGuess, ASourceFromALaterStageIsRefusedAtInit) {
  const std::string what = initError(kMeshes + blockStage("fineStage", "fine", R"(
    <InterpolatedGuess name="guess" source="@/coarseStage/state"/>
    <MechanicalState name="state" mesh="@/fine" initialGuess="@guess"/>)") +
                                     blockStage("coarseStage", "coarse", R"(
    <MechanicalState name="state" mesh="@/coarse"/>)") +
                                     "\n</Scene>");
  EXPECT_NE(what.find("guess.xml:8"), std::string::npos) << what;
  EXPECT_NE(what.find("field 'source'"), std::string::npos) << what;
  EXPECT_NE(what.find("comes later in the scene"), std::string::npos) << what;
}

TEST(InterpolatedGuess, ALargerBodyThatHoldsEveryNodeIsWarnedOf) {
  // The coarse block is twice as large each way: every fine node lies inside it.
  std::string xml = coarseThenFine();
  xml.replace(xml.find("0.04 0.04 0.08\" divisions=\"2"), 14, "0.08 0.08 0.16");
  auto scene = loadSceneFromString(xml, "guess.xml");
  scene->linkAndInit();
  const fs::path dir =
      fs::temp_directory_path() / ("sutura_interpolated_larger_" + std::to_string(::getpid()));
  RunContext context(dir, scene->messages());
  scene->run(context);
  bool warned = false;
  for (const Message& m : scene->messageList())
    warned = warned ||
             (m.severity == Severity::Warning && m.text.find("is it the same body?") != std::string::npos);
  EXPECT_TRUE(warned);
  EXPECT_TRUE(context.converged()) << "a poor start still converges";
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST(InterpolatedGuess, AMeshOfAnotherBodyIsAnErrorNamingTheField) {
  // The fine block is twice as tall: its upper half is far outside the coarse one.
  std::string xml = coarseThenFine();
  xml.replace(xml.find("0.04 0.04 0.08\" divisions=\"4"), 14, "0.04 0.04 0.16");
  std::string what;
  try {
    solveFine(xml, "fineStage");
  } catch (const InputError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("field 'maxOutside'"), std::string::npos) << what;
  EXPECT_NE(what.find("outside the rest mesh of /coarseStage/state"), std::string::npos) << what;
}

}  // namespace
}  // namespace sutura
