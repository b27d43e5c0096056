// Closing the wedge by continuation (WedgeClosingGuess closingSteps, StageSolve): the suture
// stage solved in steps ends at the same equilibrium as the one-step solve, and on a mesh
// whose one-step guess inverts elements it starts and converges (docs/model.md, "First guess").
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>

#include "framework/base/Error.h"
#include "framework/core/RunContext.h"
#include "framework/core/SceneLoader.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {
namespace {

namespace fs = std::filesystem;

struct Solved {
  bool converged = false;
  Vector x;
  std::string message;
  double energy = 0;
};

Solved solveSuture(const std::string& scene, const std::vector<std::string>& sets) {
  LoadOptions options;
  for (const auto& s : sets) options.overrides.push_back(parseFieldOverride(s));
  options.overrides.push_back(parseFieldOverride("metrics.summary=false"));
  auto loaded = loadScene(std::string(SUTURA_SOURCE_DIR) + "/scenes/" + scene + ".xml", options);
  loaded->linkAndInit();
  const fs::path dir = fs::temp_directory_path() / ("sutura-continuation-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  RunContext context(dir, loaded->messages());
  // Only the suture stage matters here; the gravity stage refuses an inverted rest shape.
  try {
    loaded->run(context);
  } catch (const InputError&) {
  }
  const MechanicalState& state = *loaded->root().child("suture")->findComponent<MechanicalState>().front();
  Solved s{state.converged(), state.positions(), state.results().solve.message, state.results().totalEnergy};
  std::error_code ec;
  fs::remove_all(dir, ec);
  return s;
}

TEST(ClosingContinuation, StepsEndAtTheOneStepEquilibrium) {
  const Solved once = solveSuture("reduction_asymmetric", {});
  ASSERT_TRUE(once.converged) << once.message;
  EXPECT_EQ(once.message.find("continuation"), std::string::npos) << "a good guess takes one step";
  const Solved steps = solveSuture("reduction_asymmetric", {"suture/closing.closingSteps=3"});
  ASSERT_TRUE(steps.converged) << steps.message;
  EXPECT_NE(steps.message.find("closing by continuation in 3 steps (t = 0.333, 0.667, 1.000"),
            std::string::npos)
      << steps.message;
  EXPECT_LT((steps.x - once.x).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_NEAR(steps.energy, once.energy, 1e-9);
}

TEST(ClosingContinuation, AMeshWhoseOneStepGuessInvertsStartsAndConverges) {
  // The Gmsh mesh with non-matching halves: one step is refused (its guess inverts), the
  // automatic continuation converges.
  const Solved once = solveSuture("reduction_nonmatching_gmsh", {"suture/closing.closingSteps=1"});
  EXPECT_FALSE(once.converged);
  EXPECT_NE(once.message.find("inverts elements"), std::string::npos) << once.message;
  const Solved automatic = solveSuture("reduction_nonmatching_gmsh", {});
  ASSERT_TRUE(automatic.converged) << automatic.message;
  EXPECT_NE(automatic.message.find("closing by continuation in"), std::string::npos) << automatic.message;
}

}  // namespace
}  // namespace sutura
