// The regression mechanism on real (tiny) scenes run in memory: a rerun passes, a changed
// parameter fails, a solve that fails is a failure; and the committed list covers every scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "framework/core/SceneLoader.h"
#include "framework/regression/RegressionCompare.h"
#include "framework/regression/RegressionList.h"
#include "framework/regression/RegressionRun.h"
#include "support/TestPaths.h"

namespace sutura {
namespace {

// A 2x2x2-cell block (27 nodes) under its own weight, fixed at its base.
std::string blockScene(const std::string& density = "1000", const std::string& maxIterations = "50") {
  return R"(<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.04" divisions="2 2 2"/>
  <Node name="gravity">
    <NeoHookean name="tissue" mesh="@/block" youngModulus="3000" poissonRatio="0.45"/>
    <Gravity name="weight" mesh="@/block" density=")" +
         density + R"(" acceleration="0 0 -9.81"/>
    <FixedConstraint name="base" mesh="@/block" region="zmin"/>
    <MechanicalState name="state" mesh="@/block"/>
    <KinsolSolver name="solver" maxIterations=")" +
         maxIterations + R"("/>
  </Node>
</Scene>)";
}

SceneSnapshot run(const std::string& xml) {
  auto scene = loadSceneFromString(xml, "block.xml");
  SceneSnapshot s = runAndSnapshot(*scene);
  s.scene = "block";
  return s;
}

TEST(RegressionScenes, RerunPassesAndChangedParameterFails) {
  const SceneSnapshot reference = run(blockScene());
  ASSERT_EQ(reference.stages.size(), 1u);
  const StageSnapshot& stage = reference.stages[0];
  EXPECT_EQ(stage.name, "gravity");
  EXPECT_TRUE(stage.converged) << stage.message;
  EXPECT_EQ(stage.nodes, 27);
  EXPECT_EQ(stage.positions.size(), 81);
  EXPECT_NE(stage.solver.find("KinsolSolver"), std::string::npos);
  // The block sags: its top is below its rest height 4 cm.
  double top = 0;
  for (int n = 0; n < stage.nodes; ++n) top = std::max(top, stage.positions[3 * n + 2]);
  EXPECT_LT(top, 0.04 - 1e-4);

  // Through the reference file and back, a rerun passes at a tight tolerance.
  const SceneSnapshot stored = parseReference(formatReference(reference), "block.ref");
  const auto same = compareSnapshots(stored, run(blockScene()), {1e-12, 1e-10});
  ASSERT_EQ(same.size(), 1u);
  EXPECT_EQ(same[0].status, RegressionStatus::Pass) << same[0].detail;

  // 10% heavier: the sag grows, the test fails.
  const auto heavier = compareSnapshots(stored, run(blockScene("1100")), {1e-9, 1e-7});
  EXPECT_EQ(heavier[0].status, RegressionStatus::Fail);
  EXPECT_GT(heavier[0].maxAbsDiff, 1e-5);
}

TEST(RegressionScenes, FailingSolveIsAFailure) {
  const SceneSnapshot reference = run(blockScene());
  const SceneSnapshot stopped = run(blockScene("1000", "1"));  // one Newton step is not enough
  ASSERT_EQ(stopped.stages.size(), 1u);
  EXPECT_FALSE(stopped.stages[0].converged);
  const auto rows = compareSnapshots(reference, stopped, {1, 1});  // even with huge tolerances
  EXPECT_EQ(rows[0].status, RegressionStatus::Fail);
  EXPECT_NE(rows[0].detail.find("did not converge"), std::string::npos) << rows[0].detail;
}

TEST(RegressionScenes, UnknownStageIsAnInputError) {
  auto scene = loadSceneFromString(blockScene(), "block.xml");
  EXPECT_THROW(runAndSnapshot(*scene, {"suture"}), InputError);
}

TEST(RegressionScenes, EverySceneIsListedOrExcluded) {
  const RegressionList list = readRegressionList(test::sourcePath("tests/regression.list"));
  EXPECT_FALSE(list.entries.empty());
  const std::vector<std::string> missing = unlistedScenes(list);
  std::string names;
  for (const auto& m : missing) names += " " + m;
  EXPECT_TRUE(missing.empty())
      << "scenes not in tests/regression.list (add them, or exclude them with a reason):" << names;
  for (const auto& e : list.entries)
    EXPECT_TRUE(std::filesystem::exists(e.scenePath)) << e.name << ": no scene file " << e.scenePath;
}

// Every reference of the list exists and is written exactly as formatReference writes what
// it holds: the current format, no hand edit, and an iteration count for every stage.
TEST(RegressionScenes, ReferencesAreInTheCurrentFormat) {
  const RegressionList list = readRegressionList(test::sourcePath("tests/regression.list"));
  for (const auto& e : list.entries) {
    const std::string path = list.referencePath(e);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const SceneSnapshot s = parseReference(text, path);
    EXPECT_EQ(formatReference(s), text)
        << path << " is not in the current format (sutura regress --update " << e.name << ")";
    for (const auto& stage : s.stages)
      EXPECT_GT(stage.iterations, 0) << path << " stage " << stage.name << ": no iteration count";
  }
}

}  // namespace
}  // namespace sutura
