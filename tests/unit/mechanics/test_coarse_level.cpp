// Grid sequencing (framework/stage/CoarseLevel.h): the scene's stages solved on a coarser
// mesh first, exporters not run, and the fine stages started from those solutions end at the
// same equilibrium as from their own guess, in fewer Newton iterations.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "framework/base/Error.h"
#include "framework/core/Node.h"
#include "framework/core/SceneLoader.h"
#include "framework/mechanics/mesh/BoxMesh.h"
#include "framework/stage/CoarseLevel.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {
namespace fs = std::filesystem;
namespace {

// A block under gravity, base fixed, in two stages (the second from the first's solution),
// with an exporter; `divisions` of the block per side.
std::string blockScene(const std::string& divisions) {
  return R"(<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.08" divisions=")" +
         divisions + R"("/>
  <Node name="sag">
    <NeoHookean mesh="@/block" youngModulus="3000" poissonRatio="0.45"/>
    <Gravity mesh="@/block" density="1000" acceleration="0 -9.81 -9.81"/>
    <FixedConstraint mesh="@/block" region="zmin"/>
    <MechanicalState name="state" mesh="@/block"/>
    <KinsolSolver/>
  </Node>
  <Node name="heavier">
    <NeoHookean mesh="@/block" youngModulus="3000" poissonRatio="0.45"/>
    <Gravity mesh="@/block" density="1500" acceleration="0 -9.81 -9.81"/>
    <FixedConstraint mesh="@/block" region="zmin"/>
    <MechanicalState name="state" mesh="@/block" initialGuess="@/sag/state"/>
    <KinsolSolver/>
  </Node>
  <VtuExporter state="@/heavier/state"/>
</Scene>)";
}

const MechanicalState& stateOf(const Scene& scene, const std::string& node) {
  return *scene.root().child(node)->findComponent<MechanicalState>().front();
}

struct Folder {
  fs::path path = fs::temp_directory_path() / ("sutura_coarse_level_" + std::to_string(::getpid()));
  Folder() { fs::create_directories(path); }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// The fine block solved as it is, without a coarse level.
std::unique_ptr<Scene> solvedFromItsOwnGuesses(const Folder& folder) {
  auto plain = loadSceneFromString(blockScene("4 4 8"), "fine.xml");
  plain->linkAndInit();
  RunContext context(folder.path, plain->messages());
  plain->run(context);
  return plain;
}

bool said(const Scene& scene, const std::string& text) {
  for (const Message& m : scene.messageList())
    if (m.text.find(text) != std::string::npos) return true;
  return false;
}

TEST(CoarseLevel, FineStagesFromCoarseSolutionsEndAtTheSameEquilibriumInFewerIterations) {
  Folder folder;
  const auto plain = solvedFromItsOwnGuesses(folder);

  auto coarse = loadSceneFromString(blockScene("2 2 4"), "coarse.xml");
  coarse->linkAndInit();
  RunContext coarseContext(folder.path / "coarse", coarse->messages());
  solveStagesOnly(*coarse, coarseContext);
  EXPECT_TRUE(coarseContext.converged());
  EXPECT_TRUE(coarseContext.outputs().empty()) << "the coarse level runs no exporter";
  EXPECT_FALSE(fs::exists(folder.path / "coarse"));
  ASSERT_TRUE(stateOf(*coarse, "sag").converged());

  auto fine = loadSceneFromString(blockScene("4 4 8"), "fine.xml");
  fine->linkAndInit();
  EXPECT_EQ(handOverCoarseSolutions(*coarse, *fine, "the coarse level"), 2);
  RunContext fineContext(folder.path, fine->messages());
  fine->run(fineContext);
  for (const std::string node : {"sag", "heavier"}) {
    SCOPED_TRACE(node);
    const MechanicalState& a = stateOf(*plain, node);
    const MechanicalState& b = stateOf(*fine, node);
    ASSERT_TRUE(a.converged());
    ASSERT_TRUE(b.converged());
    EXPECT_NEAR(b.results().totalEnergy, a.results().totalEnergy, 1e-10 * std::abs(a.results().totalEnergy));
    EXPECT_LT((b.positions() - a.positions()).lpNorm<Eigen::Infinity>(), 1e-9);
  }
  EXPECT_LT(stateOf(*fine, "sag").results().solve.iterations,
            stateOf(*plain, "sag").results().solve.iterations);
  EXPECT_TRUE(said(*fine, "guess interpolated from /sag/state of the coarse level"));
  EXPECT_EQ(stateOf(*fine, "sag").results().startedFrom, "/sag/state of the coarse level");
  EXPECT_EQ(stateOf(*plain, "sag").results().startedFrom, "");
}

TEST(CoarseLevel, ACoarseStartThatInvertsElementsGivesWayToTheStagesOwnGuess) {
  Folder folder;
  const auto plain = solvedFromItsOwnGuesses(folder);

  // A "coarse solution" mirrored through x = 0.02: every interpolated element is inverted.
  const TetMesh coarse = mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.04, 0.04, 0.08), {2, 2, 4});
  Vector mirrored = coarse.positions();
  for (int n = 0; n < coarse.nodeCount(); ++n) mirrored[3 * n] = 0.04 - mirrored[3 * n];
  auto fine = loadSceneFromString(blockScene("4 4 8"), "fine.xml");
  fine->linkAndInit();
  auto& sag = const_cast<MechanicalState&>(stateOf(*fine, "sag"));
  sag.startFromCoarse({coarse, mirrored, "a mirrored solution", true});
  RunContext context(folder.path, fine->messages());
  fine->run(context);
  ASSERT_TRUE(sag.converged());
  EXPECT_NEAR(sag.results().totalEnergy, stateOf(*plain, "sag").results().totalEnergy,
              1e-10 * std::abs(stateOf(*plain, "sag").results().totalEnergy));
  EXPECT_TRUE(said(*fine, "starting from a mirrored solution would invert elements"));
  EXPECT_EQ(sag.results().startedFrom, "") << "it started from its own guess after all";
}

TEST(CoarseLevel, AStageWithoutACoarseCounterpartStartsAsItWould) {
  auto coarse = loadSceneFromString(blockScene("2 2 4"), "coarse.xml");
  coarse->linkAndInit();  // nothing solved: nothing to hand over
  auto fine = loadSceneFromString(blockScene("4 4 8"), "fine.xml");
  fine->linkAndInit();
  EXPECT_EQ(handOverCoarseSolutions(*coarse, *fine, "the coarse level"), 0);
}

// A run that names no level: the automatic one from the threshold on (the box halves its
// divisions), none below it, and none, said, when no mesh can be made coarser.
TEST(CoarseLevel, ADefaultLevelIsTakenFromTheThresholdOnWhenAMeshCanBeMadeCoarser) {
  auto fine = loadSceneFromString(blockScene("4 4 8"), "fine.xml");
  fine->linkAndInit();
  const long tets = long(stateOf(*fine, "sag").mesh().tets.size());
  ASSERT_EQ(tets, 6 * 4 * 4 * 8);

  const DefaultCoarseLevels at = defaultCoarseLevels(*fine, tets);
  ASSERT_EQ(at.levels.size(), 1u);
  EXPECT_EQ(at.levels[0].text, "block.divisions=2 2 4");
  EXPECT_NE(at.note.find("stage sag has 768 tetrahedra (at least 768)"), std::string::npos) << at.note;
  EXPECT_NE(at.note.find("--coarse none"), std::string::npos) << at.note;

  const DefaultCoarseLevels below = defaultCoarseLevels(*fine, tets + 1);
  EXPECT_TRUE(below.levels.empty());
  EXPECT_TRUE(below.note.empty());

  auto small = loadSceneFromString(blockScene("3 3 3"), "small.xml");  // no axis of 4 cells
  small->linkAndInit();
  const DefaultCoarseLevels none = defaultCoarseLevels(*small, 1);
  EXPECT_TRUE(none.levels.empty());
  EXPECT_NE(none.note.find("no mesh of this scene can build its body coarser"), std::string::npos)
      << none.note;
  EXPECT_THROW(automaticCoarseLevel(*small), InputError);
}

// A level the run did not ask for (the default) must not make a valid scene fail: one that
// cannot be built, or whose mesh is of another body, is a warning, and the stages start from
// their own guesses, at the same equilibrium. Asked for, the same level is an error.
TEST(CoarseLevel, AnOptionalLevelThatCannotBeUsedIsAWarningNotAFailure) {
  Folder folder;
  const auto plain = solvedFromItsOwnGuesses(folder);
  const fs::path file = folder.path / "fine.xml";
  std::ofstream(file) << blockScene("4 4 8");
  struct Case {
    std::string override, warning;
  };
  for (const Case& c :
       {Case{"block.divisions=0 0 0", "coarse level 1 (block.divisions=0 0 0) was not asked for"},
        Case{"block.size=0.02 0.02 0.04", "cannot start from the coarse level ("}}) {
    SCOPED_TRACE(c.override);
    CoarseLevel level = parseCoarseLevel(c.override);
    auto asked = loadScene(file.string());
    asked->linkAndInit();
    EXPECT_THROW(
        {
          solveCoarseLevels(file.string(), {}, {level}, *asked, {});
          RunContext context(folder.path / "asked", asked->messages());
          asked->run(context);
        },
        InputError);

    level.optional = true;
    auto fine = loadScene(file.string());
    fine->linkAndInit();
    solveCoarseLevels(file.string(), {}, {level}, *fine, {});
    RunContext context(folder.path, fine->messages());
    fine->run(context);
    EXPECT_TRUE(said(*fine, c.warning));
    for (const std::string node : {"sag", "heavier"}) {
      ASSERT_TRUE(stateOf(*fine, node).converged()) << node;
      EXPECT_LT(
          (stateOf(*fine, node).positions() - stateOf(*plain, node).positions()).lpNorm<Eigen::Infinity>(),
          1e-9)
          << node;
    }
  }
}

}  // namespace
}  // namespace sutura
