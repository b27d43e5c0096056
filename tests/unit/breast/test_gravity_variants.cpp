// The gravity stage's options: the direction of gravity (standing, supine, prone) on the
// paper-style stage, and the variant that keeps the suture's stresses
// (scenes/reduction_symmetric_prestressed.xml); and the exact volumes BreastGeometry
// reports to metrics.json ("geometry"). docs/model.md for the model.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "framework/core/RunContext.h"
#include "framework/core/SceneLoader.h"
#include "framework/io/Json.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {
namespace {

namespace fs = std::filesystem;

struct Run {
  std::unique_ptr<Scene> scene;
  fs::path dir;
  bool converged = false;
  ~Run() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  const MechanicalState& state(const std::string& stage) const {
    auto states = scene->root().child(stage)->findComponent<MechanicalState>();
    if (states.size() != 1) throw std::runtime_error("no single state in " + stage);
    return *states.front();
  }
  // The apex A (region "apex") solved by `stage`.
  Vec3 apex(const std::string& stage) const {
    const MechanicalState& s = state(stage);
    const int n = s.mesh().region("apex").nodes.at(0);
    return s.positions().segment<3>(3 * n);
  }
};

std::unique_ptr<Run> run(std::unique_ptr<Scene> scene, const std::string& tag) {
  auto r = std::make_unique<Run>();
  r->dir = fs::temp_directory_path() / ("sutura-gravity-variants-" + tag + "-" + std::to_string(::getpid()));
  fs::create_directories(r->dir);
  r->scene = std::move(scene);
  r->scene->linkAndInit();
  RunContext context(r->dir, r->scene->messages());
  r->scene->run(context);
  r->converged = context.converged();
  return r;
}

std::unique_ptr<Run> runScene(const std::string& name, const std::string& acceleration) {
  LoadOptions options;
  options.overrides.push_back(parseFieldOverride("gravity/gravity.acceleration=" + acceleration));
  options.overrides.push_back(parseFieldOverride("metrics.summary=false"));
  return run(loadScene(std::string(SUTURA_SOURCE_DIR) + "/scenes/" + name + ".xml", options),
             name + "-" + std::to_string(std::hash<std::string>{}(acceleration)));
}

// Supine (gravity into the chest, -y) pushes the apex towards the chest, prone (+y) pulls it
// out; each against the same gravity stage without load (the prestressed variant changes
// its boundary conditions from the suture's, so its unloaded stage moves too).
TEST(GravityDirections, SupineAndProneConvergeAndMoveTheApexAlongY) {
  for (const std::string scene : {"reduction_symmetric", "reduction_symmetric_prestressed"}) {
    auto unloaded = runScene(scene, "0 0 0");
    ASSERT_TRUE(unloaded->converged) << scene;
    const Vec3 still = unloaded->apex("gravity");
    auto supine = runScene(scene, "0 -9.81 0");
    ASSERT_TRUE(supine->converged) << scene;
    const Vec3 lying = supine->apex("gravity");
    EXPECT_LT(lying.y(), still.y() - 1e-4) << scene << ": supine pushes A towards the chest";
    EXPECT_NEAR(lying.z(), still.z(), 1e-3) << scene << ": no vertical load";
    EXPECT_NEAR(lying.x(), 0.0, 1e-12) << scene << ": symmetric case (a mirror-symmetric mesh and load)";

    auto prone = runScene(scene, "0 9.81 0");
    ASSERT_TRUE(prone->converged) << scene;
    EXPECT_GT(prone->apex("gravity").y(), still.y() + 1e-4) << scene << ": prone pulls A out";
  }
}

// The gravity stage that keeps the suture's stresses: same rest shape as the suture (the
// incised mesh), on the suture plane, knitted; standing, A sinks, stays in the symmetry
// plane exactly (it is on the suture plane x = 0), and lands nearer the paper-style stage's
// A than half of that stage's sag (the stresses matter less than the weight for the apex).
TEST(GravityPrestressed, KeepsTheIncisedRestAndConvergesNearThePaperStyleStage) {
  auto prestressed = runScene("reduction_symmetric_prestressed", "0 0 -9.81");
  ASSERT_TRUE(prestressed->converged);
  const MechanicalState& gravity = prestressed->state("gravity");
  const MechanicalState& suture = prestressed->state("suture");
  EXPECT_EQ(gravity.mesh().points, suture.mesh().points)
      << "the rest shape is the incised mesh, not the sutured one";
  EXPECT_GT(gravity.results().minJacobian, 0.3);
  const Vec3 a = prestressed->apex("gravity");
  EXPECT_LT(a.z(), prestressed->apex("suture").z() - 5e-3);
  EXPECT_NEAR(a.x(), 0.0, 1e-12);

  // Without load the stage is the suture problem itself: it stays at the suture equilibrium.
  auto unloaded = runScene("reduction_symmetric_prestressed", "0 0 0");
  ASSERT_TRUE(unloaded->converged);
  EXPECT_LT((unloaded->state("gravity").positions() - unloaded->state("suture").positions())
                .lpNorm<Eigen::Infinity>(),
            1e-9);

  auto paper = runScene("reduction_symmetric", "0 0 -9.81");
  ASSERT_TRUE(paper->converged);
  const double sag = (paper->apex("gravity") - paper->apex("suture")).norm();
  EXPECT_GT(sag, 5e-3);
  EXPECT_LT((a - paper->apex("gravity")).norm(), 0.5 * sag);
  EXPECT_NEAR((prestressed->apex("suture") - paper->apex("suture")).norm(), 0.0, 1e-12)
      << "same suture stage";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// metrics.json "geometry": the exact volumes of the truncated sphere and of the wedge,
// against the closed forms, and the mesh's own volume.
TEST(GeometryReport, MetricsCarryTheRemovedWedgeVolume) {
  const double R = 0.08, d = 0.01, alphaL = 20, alphaR = 50;
  const std::string xml = "<Scene><BreastGeometry name=\"breast\" radius=\"" + std::to_string(R) +
                          "\" truncation=\"" + std::to_string(d) +
                          "\" alphaL=\"20\" alphaR=\"50\" resolution=\"6\"/>"
                          "<MetricsExporter name=\"metrics\" summary=\"false\"/></Scene>";
  auto r = run(loadSceneFromString(xml, "geometry.xml"), "geometry");
  ASSERT_TRUE(r->converged);
  const JsonValue metrics = parseJson(slurp(r->dir / "metrics.json"));
  const JsonObject& breast = metrics.asObject().at("geometry").asObject().at("breast").asObject();
  const double h = R - d, cap = std::numbers::pi * h * h * (3 * R - h) / 3;
  EXPECT_NEAR(breast.at("preoperativeVolume").asDouble(), cap, 1e-15);
  EXPECT_NEAR(breast.at("removedVolume").asDouble(), cap * (alphaL + alphaR) / 360, 1e-15);
  EXPECT_NEAR(breast.at("incisedVolume").asDouble(), cap * (360 - alphaL - alphaR) / 360, 1e-15);
  EXPECT_NEAR(breast.at("removedFraction").asDouble(), (alphaL + alphaR) / 360, 1e-12);
  const double meshVolume = dynamic_cast<MeshProvider&>(*r->scene->components().front()).mesh().totalVolume();
  EXPECT_EQ(breast.at("meshVolume").asDouble(), meshVolume);
  EXPECT_LT(meshVolume, breast.at("incisedVolume").asDouble())
      << "chords of the skin arc lie inside the sphere";
  EXPECT_GT(meshVolume, 0.95 * breast.at("incisedVolume").asDouble());
  EXPECT_TRUE(metrics.asObject().at("stages").asObject().empty());
}

}  // namespace
}  // namespace sutura
