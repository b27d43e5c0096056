// The symmetric problem on generated meshes with non-matching halves (BreastGeometry
// resolutionLeft = 2 resolution, scenes/reduction_front_rear_nonmatching.xml): the problem is
// mirror symmetric under x -> -x, the mesh is not, so the solved shape is mirror symmetric only
// up to the discretisation error. That mirror error, the distance from the mirror image of each
// deformed skin node to the deformed skin, must fall as the mesh is refined.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "framework/core/RunContext.h"
#include "framework/core/SceneLoader.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {
namespace {

namespace fs = std::filesystem;

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct MirrorError {
  double rms = 0, max = 0;
};

// RMS and largest distance from the mirror image of each deformed skin node to the deformed skin.
MirrorError mirrorError(const TetMesh& mesh, const Vector& x) {
  const Region& skin = mesh.region("skin");
  auto at = [&](int n) { return Vec3(x.segment<3>(3 * n)); };
  MirrorError e;
  for (int n : skin.nodes) {
    Vec3 image = at(n);
    image.x() = -image.x();
    double best = 1e300;
    for (const auto& t : skin.triangles)
      best = std::min(best, (closestOnTriangle(image, at(t[0]), at(t[1]), at(t[2])) - image).squaredNorm());
    e.rms += best;
    e.max = std::max(e.max, std::sqrt(best));
  }
  e.rms = std::sqrt(e.rms / skin.nodes.size());
  return e;
}

struct Solved {
  bool converged = false;
  int leftSutureEdges = 0, rightSutureEdges = 0;
  MirrorError suture, gravity;
};

Solved solve(int resolution) {
  LoadOptions options;
  options.overrides.push_back(parseFieldOverride("metrics.summary=false"));
  options.overrides.push_back(parseFieldOverride("breast.resolution=" + std::to_string(resolution)));
  options.overrides.push_back(parseFieldOverride("breast.resolutionLeft=" + std::to_string(2 * resolution)));
  auto scene =
      loadScene(std::string(SUTURA_SOURCE_DIR) + "/scenes/reduction_front_rear_nonmatching.xml", options);
  scene->linkAndInit();
  const fs::path dir =
      fs::temp_directory_path() /
      ("sutura-nonmatching-mirror-" + std::to_string(resolution) + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  RunContext context(dir, scene->messages());
  scene->run(context);
  std::error_code ec;
  fs::remove_all(dir, ec);
  Solved r;
  r.converged = context.converged();
  for (const std::string stage : {"suture", "gravity"}) {
    const MechanicalState& state = *scene->root().child(stage)->findComponent<MechanicalState>().front();
    const TetMesh& mesh = state.mesh();
    r.leftSutureEdges = static_cast<int>(mesh.region("sutureLeft").edges.size());
    r.rightSutureEdges = static_cast<int>(mesh.region("sutureRight").edges.size());
    (stage == "suture" ? r.suture : r.gravity) = mirrorError(mesh, state.positions());
  }
  return r;
}

TEST(NonMatchingHalves, MirrorErrorOfTheSymmetricCaseFallsWithRefinement) {
  const Solved coarse = solve(4), fine = solve(6);
  ASSERT_TRUE(coarse.converged);
  ASSERT_TRUE(fine.converged);
  // Genuinely non-matching: the suture lines have different node counts.
  EXPECT_EQ(coarse.rightSutureEdges, 4);
  EXPECT_EQ(coarse.leftSutureEdges, 8);
  EXPECT_EQ(fine.leftSutureEdges, 12);
  for (const auto& [stage, c, f] : {std::tuple{"suture", coarse.suture, fine.suture},
                                    std::tuple{"gravity", coarse.gravity, fine.gravity}}) {
    RecordProperty(std::string(stage) + "RmsCoarseMm", std::to_string(c.rms * 1e3));
    RecordProperty(std::string(stage) + "RmsFineMm", std::to_string(f.rms * 1e3));
    std::printf("%s: mirror error RMS %.3f -> %.3f mm, max %.3f -> %.3f mm\n", stage, c.rms * 1e3,
                f.rms * 1e3, c.max * 1e3, f.max * 1e3);
    EXPECT_LT(f.rms, 0.8 * c.rms) << stage;
    // Discretisation error, not a broken symmetry: well under the sag by gravity (~10 mm).
    EXPECT_LT(f.rms, 1e-3) << stage;
  }
}

}  // namespace
}  // namespace sutura
