// The three exporters on a tiny block scene run in memory: the files exist, metrics.json
// carries the numbers of the solved state, and a solve that did not converge is marked.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/core/SceneLoader.h"
#include "framework/io/Json.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {
namespace {

namespace fs = std::filesystem;

std::string blockScene(const std::string& maxIterations, const std::string& exporterExtras = "") {
  return R"(<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.04" divisions="2 2 2"/>
  <Node name="gravity">
    <NeoHookean name="tissue" mesh="@/block" youngModulus="3000" poissonRatio="0.45"/>
    <Gravity name="weight" mesh="@/block" density="1000" acceleration="0 0 -9.81"/>
    <FixedConstraint name="base" mesh="@/block" region="zmin"/>
    <MechanicalState name="state" mesh="@/block"/>
    <KinsolSolver name="solver" maxIterations=")" +
         maxIterations + R"("/>
  </Node>
  <VtuExporter name="vtu" state="@/gravity/state" skinRegion="zmax" encoding="ascii")" +
         exporterExtras + R"(/>
  <SvgViewExporter name="svg" state="@/gravity/state" curves="xmin_zmax"/>
  <MetricsExporter name="metrics" apexRegion="xmax_ymax_zmax" curves="xmin_zmax" skinRegion="boundary" summary="false"/>
</Scene>)";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Ran {
  std::unique_ptr<Scene> scene;
  fs::path dir;
  bool converged = false;
  ~Ran() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

std::unique_ptr<Ran> runScene(const std::string& xml, const std::string& tag) {
  auto r = std::make_unique<Ran>();
  r->dir = fs::temp_directory_path() / ("sutura-exporters-" + tag + "-" + std::to_string(::getpid()));
  fs::create_directories(r->dir);
  r->scene = loadSceneFromString(xml, "block.xml");
  r->scene->link();
  r->scene->init();
  RunContext context(r->dir, r->scene->messages());
  r->scene->run(context);
  r->converged = context.converged();
  return r;
}

const MechanicalState& stateOf(const Scene& scene) {
  for (Component* c : scene.components())
    if (auto* s = dynamic_cast<MechanicalState*>(c)) return *s;
  throw std::runtime_error("no state");
}

TEST(Exporters, WriteFilesAndMetricsOfTheSolvedState) {
  auto r = runScene(blockScene("50"), "ok");
  ASSERT_TRUE(r->converged);
  for (const char* f :
       {"gravity.vtu", "gravity_skin.vtu", "gravity_frontal.svg", "gravity_lateral.svg", "metrics.json"})
    EXPECT_TRUE(fs::exists(r->dir / f)) << f;
  const MechanicalState& state = stateOf(*r->scene);

  const JsonValue metrics = parseJson(slurp(r->dir / "metrics.json"));
  EXPECT_TRUE(metrics.asObject().at("converged").asBool());
  const JsonObject& stage = metrics.asObject().at("stages").asObject().at("gravity").asObject();
  EXPECT_EQ(stage.at("nodes").asInteger(), 27);
  EXPECT_EQ(stage.at("tetrahedra").asInteger(), state.mesh().tetCount());
  EXPECT_NEAR(stage.at("volume").asObject().at("before").asDouble(), 0.04 * 0.04 * 0.04, 1e-18);
  // Compressed by its weight: less volume after.
  EXPECT_LT(stage.at("volume").asObject().at("after").asDouble(), 0.04 * 0.04 * 0.04);
  EXPECT_EQ(stage.at("energy").asObject().at("total").asDouble(), state.results().totalEnergy);
  EXPECT_EQ(stage.at("iterations").asInteger(), state.results().solve.iterations);
  EXPECT_EQ(stage.at("minDetF").asDouble(), state.results().minJacobian);
  const JsonObject& probes = stage.at("probes").asObject();
  // The apex is the corner (0.04, 0.04, 0.04): its displacement is its node's.
  const Region& corner = state.mesh().region("xmax_ymax_zmax");
  ASSERT_EQ(corner.nodes.size(), 1u);
  const Vec3 u = state.positions().segment<3>(3 * corner.nodes[0]) - state.mesh().points.col(corner.nodes[0]);
  const JsonArray& d = probes.at("apex").asObject().at("displacement").asArray();
  for (int k = 0; k < 3; ++k) EXPECT_EQ(d[k].asDouble(), u[k]);
  EXPECT_LT(u.z(), -1e-4);  // the top sinks
  // Projection = max y of the solved nodes.
  double maxY = -1;
  for (int n = 0; n < 27; ++n) maxY = std::max(maxY, state.positions()[3 * n + 1]);
  EXPECT_EQ(probes.at("projection").asObject().at("value").asDouble(), maxY);
  EXPECT_NEAR(probes.at("curves").asObject().at("xmin_zmax").asObject().at("restLength").asDouble(), 0.04,
              1e-15);
  EXPECT_GT(probes.at("skin").asObject().at("maxStretch").asDouble(), 1.0);

  const std::string vtu = slurp(r->dir / "gravity.vtu");
  for (const char* name :
       {"\"displacement\"", "\"detF\"", "\"energyDensity\"", "\"converged\"", "\"region:zmin\""})
    EXPECT_NE(vtu.find(name), std::string::npos) << name;
  EXPECT_EQ(vtu.find("NotConverged"), std::string::npos);
  EXPECT_NE(slurp(r->dir / "gravity_skin.vtu").find("\"skinStretch\""), std::string::npos);
  const std::string svg = slurp(r->dir / "gravity_frontal.svg");
  EXPECT_NE(svg.find("scalebar"), std::string::npos);
  EXPECT_NE(svg.find("gravity - frontal view"), std::string::npos);
  EXPECT_EQ(svg.find("NOT CONVERGED"), std::string::npos);
}

TEST(Exporters, NotConvergedIsMarkedInEveryOutput) {
  auto r = runScene(blockScene("1"), "nc");
  ASSERT_FALSE(r->converged);
  // The VTU's flag is a number (0 here; read back in tests/python/test_output_readers.py):
  // no VTK String array, which meshio cannot read.
  EXPECT_NE(slurp(r->dir / "gravity.vtu").find("\"converged\""), std::string::npos);
  EXPECT_EQ(slurp(r->dir / "gravity.vtu").find("type=\"String\""), std::string::npos);
  EXPECT_NE(slurp(r->dir / "gravity_frontal.svg").find("NOT CONVERGED"), std::string::npos);
  const JsonValue metrics = parseJson(slurp(r->dir / "metrics.json"));
  EXPECT_FALSE(metrics.asObject().at("converged").asBool());
  EXPECT_FALSE(metrics.asObject().at("stages").asObject().at("gravity").asObject().at("converged").asBool());
}

// A region an exporter names is checked when the scene is initialized, before any stage is
// solved: a misspelt name must not end a long run after its solve. Each case names the
// exporter line, the field and the region; a region of the wrong kind is named as such.
TEST(Exporters, NamedRegionsAreCheckedBeforeTheSolve) {
  struct Case {
    std::string exporter, field, region, expected;
  };
  const std::vector<Case> cases = {
      {"MetricsExporter summary=\"false\"", "apexRegion", "nipple", "no region 'nipple' (points regions:"},
      {"MetricsExporter summary=\"false\"", "curves", "xmin_zmax nope", "no region 'nope' (curve regions:"},
      {"MetricsExporter summary=\"false\"", "skinRegion", "xmin_zmax", "is a curve region, not a surface"},
      {"SvgViewExporter state=\"@/s/state\"", "curves", "nope", "no region 'nope' (curve regions:"},
      {"SvgViewExporter state=\"@/s/state\"", "curves", "zmin", "is a surface region, not a curve"},
      {"VtuExporter state=\"@/s/state\"", "skinRegion", "nope", "no region 'nope' (surface regions:"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.exporter + " " + c.field + "=" + c.region);
    auto scene = loadSceneFromString(R"(<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.04" divisions="1 1 1"/>
  <Node name="s">
    <NeoHookean mesh="@/block"/>
    <FixedConstraint mesh="@/block" region="zmin"/>
    <MechanicalState name="state" mesh="@/block"/>
    <KinsolSolver/>
  </Node>
  <)" + c.exporter + " " + c.field + "=\"" +
                                         c.region + R"("/>
</Scene>)",
                                     "bad.xml");
    scene->link();
    try {
      scene->init();
      ADD_FAILURE() << "the scene was initialized";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.xml:9"), std::string::npos) << what;
      EXPECT_NE(what.find("field '" + c.field + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(c.expected), std::string::npos) << what;
    }
    EXPECT_FALSE(stateOf(*scene).solved());
  }
}

}  // namespace
}  // namespace sutura
