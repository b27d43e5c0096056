// Mirror symmetry of the solved symmetric scenes (scenes/reduction_symmetric.xml and
// scenes/reduction_front_rear.xml): their meshes are mirror images of themselves under
// x -> -x (tests/unit/breast/test_breast_geometry.cpp), and so are their loads and
// conditions (θ = 0, αL = αR). The knitting is written one way (γR follows γL), but on
// mirror-image curves it asks the mirror-image condition. So the solved fields of both
// stages must be mirror images to round-off and solver tolerance: node by node
// x_n = M x_m(n), M = diag(−1, 1, 1), m(n) the node at n's mirror position. Measured
// 1e-16 m on main; a broken symmetry (a one-sided weight, a sign) moves it by far more.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <map>

#include "framework/core/RunContext.h"
#include "framework/core/SceneLoader.h"
#include "framework/stage/MechanicalState.h"
#include "tests/support/MirrorNodes.h"

namespace sutura {
namespace {

namespace fs = std::filesystem;

using test::mirrorNodes;

// Largest |x_n − M x_m(n)| over the nodes (m).
double mirrorDefect(const Vector& x, const std::vector<int>& mirror) {
  double worst = 0;
  for (size_t n = 0; n < mirror.size(); ++n) {
    Vec3 image = x.segment<3>(3 * mirror[n]);
    image.x() = -image.x();
    worst = std::max(worst, (x.segment<3>(3 * n) - image).norm());
  }
  return worst;
}

class MirrorSymmetry : public ::testing::TestWithParam<std::string> {};

TEST_P(MirrorSymmetry, SolvedFieldsOfBothStagesAreMirrorImages) {
  const std::string name = GetParam();
  LoadOptions options;
  options.overrides.push_back(parseFieldOverride("metrics.summary=false"));
  auto scene = loadScene(std::string(SUTURA_SOURCE_DIR) + "/scenes/" + name + ".xml", options);
  scene->linkAndInit();
  const fs::path dir =
      fs::temp_directory_path() / ("sutura-mirror-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  RunContext context(dir, scene->messages());
  scene->run(context);
  std::error_code ec;
  fs::remove_all(dir, ec);
  ASSERT_TRUE(context.converged()) << name;
  // Mirror pairs from the incised mesh (after the suture, paired cut-face nodes coincide).
  std::vector<int> mirror;
  for (const std::string stage : {"suture", "gravity"}) {
    auto states = scene->root().child(stage)->findComponent<MechanicalState>();
    ASSERT_EQ(states.size(), 1u);
    const MechanicalState& state = *states.front();
    const TetMesh& mesh = state.mesh();
    if (mirror.empty()) {
      mirror = mirrorNodes(mesh);
      ASSERT_EQ(std::count(mirror.begin(), mirror.end(), -1), 0) << name << ": the mesh is not symmetric";
    }
    ASSERT_EQ(static_cast<size_t>(mesh.nodeCount()), mirror.size());
    // The stage's rest configuration (for the gravity stage: the sutured shape) is symmetric.
    EXPECT_LT(mirrorDefect(mesh.positions(), mirror), 1e-10) << name << " " << stage << ": rest positions";
    const Vector& x = state.positions();
    const double displacement = (x - mesh.positions()).lpNorm<Eigen::Infinity>();
    EXPECT_GT(displacement, 1e-3) << name << " " << stage << ": the stage moves the breast";
    const double defect = mirrorDefect(x, mirror);
    EXPECT_LT(defect, 1e-10) << name << " " << stage;
    std::printf("%s %s: mirror defect %.3e m (largest displacement %.3e m)\n", name.c_str(), stage.c_str(),
                defect, displacement);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, MirrorSymmetry,
                         ::testing::Values("reduction_symmetric", "reduction_front_rear",
                                           "reduction_symmetric_prestressed"));

}  // namespace
}  // namespace sutura
