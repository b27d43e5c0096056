// Every reported energy is independent of where the origin is: translating the rest shape
// and the positions together changes no term's value, gradient or Hessian, and a whole
// stage solved on a translated mesh reports the same energies (docs/model.md, "Energies").
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "components/forcefields/Chassaignac.h"
#include "components/forcefields/Gravity.h"
#include "components/forcefields/NeoHookean.h"
#include "components/forcefields/SkinMembrane.h"
#include "framework/core/RunContext.h"
#include "framework/core/SceneLoader.h"
#include "framework/stage/MechanicalState.h"
#include "tests/unit/forcefields/ForceFieldTestSupport.h"

namespace sutura {
namespace {

namespace fs = std::filesystem;

// The same term on `rest` and on `rest` moved by `shift`, at x and x + shift.
template <class Make>
void expectTranslationInvariant(const TetMesh& rest, const Vector& x, const Vec3& shift, Make make,
                                const char* what) {
  TetMesh moved = rest;
  moved.points.colwise() += shift;
  const auto a = make(rest);
  const auto b = make(moved);
  const auto ra = test::assemble(*a, x);
  const auto rb = test::assemble(*b, test::transformed(x, Mat3::Identity(), shift));
  EXPECT_NEAR(rb.value, ra.value, 1e-12 * (std::abs(ra.value) + 1e-12)) << what;
  EXPECT_LT((rb.gradient - ra.gradient).norm(), 1e-9 * (ra.gradient.norm() + 1e-12)) << what;
  EXPECT_LT((rb.hessian - ra.hessian).norm(), 1e-9 * (ra.hessian.norm() + 1e-12)) << what;
}

TEST(TranslationInvariance, EveryEnergyTermIgnoresTheOrigin) {
  const TetMesh rest = test::makeBox(2, 2, 2, 0.04, 0.03, 0.05);
  Vector x = test::flatten(rest.points);
  for (int i = 0; i < x.size(); ++i) x[i] = 1.02 * x[i] + 0.001 * std::sin(3.0 * i);
  const Vec3 shift(0.37, -1.5, 2.25);
  expectTranslationInvariant(
      rest, x, shift, [](const TetMesh& m) { return std::make_unique<NeoHookeanTerm>(m, 1034.0, 9310.0); },
      "NeoHookean");
  expectTranslationInvariant(
      rest, x, shift,
      [](const TetMesh& m) {
        return std::make_unique<SkinMembraneTerm>(m, m.regions.at("boundary").triangles, 28.9, 57.9);
      },
      "SkinMembrane");
  expectTranslationInvariant(
      rest, x, shift,
      [](const TetMesh& m) {
        return std::make_unique<ChassaignacTerm>(m, m.regions.at("boundary").triangles, 500.0, 1e-4);
      },
      "ChassaignacLayer");
  expectTranslationInvariant(
      rest, x, shift,
      [](const TetMesh& m) { return std::make_unique<GravityTerm>(m, 1000.0, Vec3(0.2, -1.0, -9.81)); },
      "Gravity");
}

// A block with every energy, solved at the origin and 1 m away: the same energies.
std::map<std::string, double> solvedEnergies(const std::string& origin) {
  const fs::path dir = fs::temp_directory_path() / ("sutura-translation-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "block.xml";
  std::ofstream(file) << R"(<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.04" divisions="3 3 3" origin=")"
                      << origin << R"("/>
  <Node name="stage">
    <NeoHookean name="tissue" mesh="@/block" youngModulus="3000" poissonRatio="0.45"/>
    <SkinMembrane name="skin" mesh="@/block" region="zmax" youngModulus="56e3" thickness="1.55e-3" poissonRatio="0.5"/>
    <ChassaignacLayer name="layer" mesh="@/block" region="xmin" coefficient="500"/>
    <Gravity name="weight" mesh="@/block" density="1000" acceleration="0.5 2 -9.81"/>
    <FixedConstraint name="base" mesh="@/block" region="zmin"/>
    <MechanicalState name="state" mesh="@/block"/>
    <KinsolSolver name="solver"/>
  </Node>
</Scene>
)";
  auto scene = loadScene(file.string(), {});
  scene->linkAndInit();
  RunContext context(dir, scene->messages());
  scene->run(context);
  EXPECT_TRUE(context.converged());
  std::map<std::string, double> energies;
  const MechanicalState& state = *scene->root().child("stage")->findComponent<MechanicalState>().front();
  for (const auto& e : state.results().energies) energies[e.component] = e.energy;
  energies["total"] = state.results().totalEnergy;
  std::error_code ec;
  fs::remove_all(dir, ec);
  return energies;
}

TEST(TranslationInvariance, AStageReportsTheSameEnergiesOnATranslatedMesh) {
  const auto here = solvedEnergies("0 0 0");
  const auto there = solvedEnergies("0.6 -0.5 0.7");
  ASSERT_EQ(here.size(), 5u);
  for (const auto& [name, value] : here) {
    ASSERT_TRUE(there.count(name)) << name;
    EXPECT_NEAR(there.at(name), value, 1e-9 * std::abs(here.at("total")) + 1e-15) << name;
  }
  EXPECT_LT(here.at("/stage/weight"), 0.0) << "the block sags: gravity does negative work from rest";
}

}  // namespace
}  // namespace sutura
