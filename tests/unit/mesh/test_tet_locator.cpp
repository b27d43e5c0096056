// TetLocator (framework/mechanics/mesh/TetLocator.h) against a brute-force search over every
// tetrahedron: points inside a box and a Gmsh breast mesh, in their rest and in a deformed
// configuration, and points just outside, which get the least-outside tetrahedron.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "framework/mechanics/mesh/BoxMesh.h"
#include "framework/mechanics/mesh/GmshReader.h"
#include "framework/mechanics/mesh/TetLocator.h"
#include "tests/support/TestPaths.h"

namespace sutura {
namespace {

// -min barycentric coordinate of p in tetrahedron t of `points`.
double outsideOf(const TetMesh& m, const Eigen::Matrix3Xd& points, int t, const Eigen::Vector3d& p) {
  const auto& v = m.tets[t];
  Eigen::Matrix3d edges;
  for (int a = 0; a < 3; ++a) edges.col(a) = points.col(v[a + 1]) - points.col(v[0]);
  const Eigen::Vector3d w = edges.inverse() * (p - points.col(v[0]));
  return -std::min({1 - w.sum(), w[0], w[1], w[2]});
}

double bruteLeastOutside(const TetMesh& m, const Eigen::Matrix3Xd& points, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int t = 0; t < m.tetCount(); ++t) best = std::min(best, outsideOf(m, points, t, p));
  return best;
}

// Random points in random tetrahedra must be found inside one, with weights that give the
// point back; points pushed out through boundary faces (by a tenth of the face's size, a
// fraction of a tetrahedron) get the least-outside tetrahedron of the whole mesh.
void checkAgainstBruteForce(const TetMesh& m, const Eigen::Matrix3Xd& points, int samples,
                            bool outside = true) {
  const mesh::TetLocator locator(m, points);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> tet(0, m.tetCount() - 1);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int s = 0; s < samples; ++s) {
    double w[4], sum = 0;
    for (double& x : w) sum += (x = -std::log(unit(rng) + 1e-300));
    const auto& v = m.tets[tet(rng)];
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) p += w[a] / sum * points.col(v[a]);
    const mesh::TetLocation l = locator.locate(p);
    ASSERT_GE(l.tet, 0);
    EXPECT_LE(l.outside, 1e-12);
    Eigen::Vector3d back = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) back += l.weights[a] * points.col(m.tets[l.tet][a]);
    EXPECT_LT((back - p).norm(), 1e-12 * (1 + p.norm()));
  }
  if (!outside) return;
  // Just outside: a boundary face's centroid moved out along its normal by a tenth of its size.
  int outsideChecked = 0;
  for (const auto& f : m.boundaryTriangles()) {
    if (outsideChecked == samples / 4) break;
    const Eigen::Vector3d a = points.col(f[0]), b = points.col(f[1]), c = points.col(f[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const Eigen::Vector3d p = (a + b + c) / 3 + 0.1 * std::sqrt(n.norm()) * n.normalized();
    const mesh::TetLocation l = locator.locate(p);
    ASSERT_GE(l.tet, 0);
    EXPECT_GT(l.outside, 0);
    EXPECT_NEAR(l.outside, bruteLeastOutside(m, points, p), 1e-12);
    EXPECT_NEAR(l.weights[0] + l.weights[1] + l.weights[2] + l.weights[3], 1.0, 1e-12);
    ++outsideChecked;
  }
  EXPECT_EQ(outsideChecked, samples / 4);
}

TEST(TetLocator, FindsPointsOfABoxAsABruteForceSearchDoes) {
  const TetMesh m = mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.3, 0.2, 0.1), {6, 4, 3});
  checkAgainstBruteForce(m, m.points, 400);
}

TEST(TetLocator, FindsPointsOfADeformedGmshBreastMesh) {
  const TetMesh m = mesh::readGmsh(test::dataPath("meshes/breast_symmetric.msh"));
  checkAgainstBruteForce(m, m.points, 200);
  // A smooth deformation (every tetrahedron keeps its orientation): locate in the deformed shape.
  Eigen::Matrix3Xd deformed = m.points;
  for (int n = 0; n < m.nodeCount(); ++n) {
    const Eigen::Vector3d x = m.points.col(n);
    deformed.col(n) = x + Eigen::Vector3d(0.1 * x.y(), 0.05 * std::sin(20 * x.z()), -0.1 * x.x());
  }
  for (int t = 0; t < m.tetCount(); ++t) {
    const auto& v = m.tets[t];
    Eigen::Matrix3d e;
    for (int a = 0; a < 3; ++a) e.col(a) = deformed.col(v[a + 1]) - deformed.col(v[0]);
    ASSERT_GT(e.determinant(), 0) << "the test's deformation inverts tetrahedron " << t;
  }
  checkAgainstBruteForce(m, deformed, 200);
}

TEST(TetLocator, AFlatMeshGetsAboutAsManyCellsAsTetrahedra) {
  // 0.3 m x 0.2 m x 1 um: cells of the flat side's cube-root size would number ~1e9.
  const TetMesh m = mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.3, 0.2, 1e-6), {6, 4, 1});
  const mesh::TetLocator locator(m);
  EXPECT_LE(locator.cellCount(), 4 * m.tetCount() + 64);
  checkAgainstBruteForce(m, m.points, 200, false);
}

TEST(TetLocator, AMeshWithoutTetrahedraLocatesNothing) {
  TetMesh empty;
  EXPECT_EQ(mesh::TetLocator(empty).locate(Eigen::Vector3d::Zero()).tet, -1);
}

}  // namespace
}  // namespace sutura
