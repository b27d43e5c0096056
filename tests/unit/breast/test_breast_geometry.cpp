// The embedded breast mesh: size, regions, geometry of each region, volume convergence,
// element quality, non-matching cut faces, and the component's checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "components/breast/BreastGeometry.h"
#include "components/breast/BreastMeshGenerator.h"
#include "framework/core/SceneLoader.h"
#include "framework/mechanics/mesh/CurveChains.h"
#include "framework/mechanics/mesh/SurfaceExtraction.h"
#include "framework/stage/CoarseLevel.h"
#include "tests/support/MirrorNodes.h"

namespace sutura::breast {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

BreastShape frontRear() {
  BreastShape s;
  s.rearLeftDeg = s.rearRightDeg = 30;
  return s;
}

double phiOf(const Vec3& p) { return std::atan2(-p.x(), -p.z()); }
double rhoOf(const Vec3& p) { return std::hypot(p.x(), p.z()); }

TEST(BreastGeometry, DefaultTetCountIsNearThePapers) {
  // The paper's meshes have 1246, 1376 and 1539 tetrahedra (§6.2-6.4); ours 1520 at n = 6
  // (32 layers, 8 next to the axis).
  BreastShape asym;
  asym.alphaLeftDeg = 15;
  asym.alphaRightDeg = 45;
  for (const BreastShape& s : {BreastShape{}, frontRear(), asym}) {
    const TetMesh m = generateBreastMesh(s);
    EXPECT_GE(m.tetCount(), 1100);
    EXPECT_LE(m.tetCount(), 1700);
  }
  // The same kept angle, the same layers: the asymmetric wedge only turns the mesh.
  EXPECT_EQ(generateBreastMesh(asym).tetCount(), generateBreastMesh(BreastShape{}).tetCount());
}

TEST(BreastGeometry, TetCountFollowsTheConstruction) {
  // Per φ layer: 3 tets per prism away from the axis, 2 per pyramid, 1 per axis tet. An odd
  // layer count leaves nothing to merge near the axis.
  BreastShape s;
  s.meridianSubdivisions = 5;
  s.angularLayers = 7;
  const int n = 5;
  BreastMeshInfo info;
  EXPECT_EQ(generateBreastMesh(s, &info).tetCount(), 7 * (3 * (n - 1) * (n - 1) + 2 * (n - 1) + n));
  EXPECT_EQ(info.axisLayers, 7);
  EXPECT_EQ(info.coarseColumns, 0);
  // 16 layers at n = 6: column 1 (next to the axis) gets 8, the others 16. Per layer of
  // column 1: 1 tet per axis triangle (n), 2 per pyramid (n - 1), and at the 2:1 interface
  // with column 2, 4 per lower triangle (two coarse nodes, n - 1) and 5 per upper one (n - 2);
  // the (n - 2)² triangles of columns >= 2 make 3 tets per fine layer.
  s.meridianSubdivisions = 6;
  s.angularLayers = 16;
  const int m = 6;
  const TetMesh mesh = generateBreastMesh(s, &info);
  ASSERT_EQ(info.axisLayers, 8);
  ASSERT_EQ(info.coarseColumns, 1);
  EXPECT_EQ(mesh.tetCount(), 8 * (m + 2 * (m - 1) + 4 * (m - 1) + 5 * (m - 2)) + 16 * 3 * (m - 2) * (m - 2));
}

TEST(BreastGeometry, EveryRegionIsPresentAndNonEmpty) {
  const std::vector<std::string> always = {
      "all",  "skin",       "back",        "cutLeft",      "cutRight",      "cutFaces", "chassaignac",
      "axis", "sutureLeft", "sutureRight", "baseLineLeft", "baseLineRight", "fold",     "apex"};
  const std::vector<std::string> rear = {"rearLeft", "rearRight", "rearLineLeft", "rearLineRight"};
  const TetMesh plain = generateBreastMesh(BreastShape{});
  const TetMesh cut = generateBreastMesh(frontRear());
  for (const auto& name : always) {
    ASSERT_TRUE(plain.hasRegion(name)) << name;
    ASSERT_TRUE(cut.hasRegion(name)) << name;
    EXPECT_FALSE(plain.region(name).nodes.empty()) << name;
  }
  for (const auto& name : rear) {
    EXPECT_FALSE(plain.hasRegion(name)) << name;
    ASSERT_TRUE(cut.hasRegion(name)) << name;
    EXPECT_FALSE(cut.region(name).nodes.empty()) << name;
  }
  EXPECT_EQ(plain.region("all").kind, RegionKind::Volume);
  EXPECT_EQ(plain.region("skin").kind, RegionKind::Surface);
  EXPECT_EQ(plain.region("axis").kind, RegionKind::Curve);
  EXPECT_EQ(plain.region("apex").kind, RegionKind::Points);
  // Every boundary triangle is in exactly one of skin, chassaignac, cutLeft, cutRight.
  for (const TetMesh* m : {&plain, &cut}) {
    const size_t classified = m->region("skin").triangles.size() + m->region("chassaignac").triangles.size() +
                              m->region("cutFaces").triangles.size();
    EXPECT_EQ(classified, m->boundaryTriangles().size());
    EXPECT_EQ(m->region("chassaignac").triangles.size(),
              m->region("back").triangles.size() +
                  (m->hasRegion("rearLeft")
                       ? m->region("rearLeft").triangles.size() + m->region("rearRight").triangles.size()
                       : 0));
  }
}

TEST(BreastGeometry, RegionsLieWhereTheModelSays) {
  const BreastShape s = frontRear();
  const TetMesh m = generateBreastMesh(s);
  const Vec3 centre(0, -s.truncation, 0);
  const double tol = 1e-12;
  for (int n : m.region("skin").nodes) EXPECT_NEAR((m.points.col(n) - centre).norm(), s.radius, tol);
  for (int n : m.region("chassaignac").nodes) EXPECT_NEAR(m.points(1, n), 0.0, tol);
  for (int n : m.region("axis").nodes) EXPECT_NEAR(rhoOf(m.points.col(n)), 0.0, tol);
  for (int n : m.region("fold").nodes) {
    EXPECT_NEAR(m.points(1, n), 0.0, tol);
    EXPECT_NEAR(rhoOf(m.points.col(n)), s.baseRadius(), 1e-12);
  }
  // Cut faces: on the half-planes φ = +αR (right) and φ = -αL (left).
  for (int n : m.region("cutRight").nodes)
    if (rhoOf(m.points.col(n)) > 1e-12) {
      EXPECT_NEAR(phiOf(m.points.col(n)), s.alphaRightDeg * kDeg, 1e-9);
    }
  for (int n : m.region("cutLeft").nodes)
    if (rhoOf(m.points.col(n)) > 1e-12) {
      EXPECT_NEAR(phiOf(m.points.col(n)), -s.alphaLeftDeg * kDeg, 1e-9);
    }
  // Rear faces in their sectors next to the cut faces.
  for (int n : m.region("rearRight").nodes)
    if (rhoOf(m.points.col(n)) > 1e-12) {
      EXPECT_LE(phiOf(m.points.col(n)), (s.alphaRightDeg + s.rearRightDeg) * kDeg + 1e-9);
    }
  // Suture lines: chains from the apex A to the rim, on the skin and on their cut face.
  const Vec3 apex(0, s.apexHeight(), 0);
  ASSERT_EQ(m.region("apex").nodes.size(), 1u);
  EXPECT_NEAR((m.points.col(m.region("apex").nodes[0]) - apex).norm(), 0.0, tol);
  for (const char* name : {"sutureLeft", "sutureRight", "axis"}) {
    const mesh::CurveChain chain = mesh::singleChain(m.region(name));
    EXPECT_FALSE(chain.closed);
    EXPECT_NEAR((m.points.col(chain.nodes.front()) - apex).norm(), 0.0, tol) << name << " starts at A";
  }
  for (const char* name : {"sutureLeft", "sutureRight"}) {
    const mesh::CurveChain chain = mesh::singleChain(m.region(name));
    EXPECT_NEAR(m.points(1, chain.nodes.back()), 0.0, tol) << name << " ends on the rim";
    // Both suture lines are meridian arcs of the sphere: length R (π/2 - asin(d/R)) up to the chords.
    const double arc = s.radius * (std::numbers::pi / 2 - std::asin(s.truncation / s.radius));
    EXPECT_NEAR(mesh::curveLength(m, m.region(name).edges), arc, 0.01 * arc);
  }
  // Rear lines end on the trunk plane and lie on the cut faces.
  for (const char* name : {"rearLineLeft", "rearLineRight"}) {
    std::set<int> face(m.region(std::string(name) == "rearLineLeft" ? "cutLeft" : "cutRight").nodes.begin(),
                       m.region(std::string(name) == "rearLineLeft" ? "cutLeft" : "cutRight").nodes.end());
    for (int n : m.region(name).nodes) {
      EXPECT_NEAR(m.points(1, n), 0.0, tol);
      EXPECT_TRUE(face.count(n)) << name;
    }
  }
}

TEST(BreastGeometry, SurfacesFaceOutward) {
  const BreastShape s;
  const TetMesh m = generateBreastMesh(s);
  const Vec3 centre(0, -s.truncation, 0);
  for (const auto& tri : m.region("skin").triangles) {
    const Vec3 mid = (m.points.col(tri[0]) + m.points.col(tri[1]) + m.points.col(tri[2])) / 3;
    EXPECT_GT(mesh::areaVector(m, tri).dot(mid - centre), 0);
  }
  for (const auto& tri : m.region("back").triangles) EXPECT_LT(mesh::areaVector(m, tri).y(), 0);
  // The boundary is closed: its area vectors sum to zero.
  Vec3 sum = Vec3::Zero();
  for (const auto& tri : m.boundaryTriangles()) sum += mesh::areaVector(m, tri);
  EXPECT_LT(sum.norm(), 1e-12);
}

TEST(BreastGeometry, VolumeConvergesToTheIncisedSphericalCap) {
  BreastShape s;
  s.alphaLeftDeg = 15;
  s.alphaRightDeg = 45;
  double previous = 1;
  for (int n : {4, 8, 12}) {
    s.meridianSubdivisions = n;
    const TetMesh m = generateBreastMesh(s);
    const double error = std::abs(m.totalVolume() - s.incisedVolume()) / s.incisedVolume();
    EXPECT_LT(error, previous * 0.6) << "n = " << n;  // chords: the error falls like 1/n^2
    previous = error;
  }
  EXPECT_LT(previous, 0.015);
  // The default shape is the macromastia volume (~1000 mL) before incision.
  EXPECT_NEAR(BreastShape{}.capVolume() * 1e6, 1026.3, 0.1);
}

TEST(BreastGeometry, TetrahedraAreNotFlat) {
  BreastMeshInfo info;
  generateBreastMesh(BreastShape{}, &info);
  EXPECT_GT(info.quality.minDihedralDegrees, 20.0);  // 26.7° (18.6° with one layer at the axis)
  EXPECT_LT(info.quality.maxDihedralDegrees, 150.0);
  EXPECT_LT(info.quality.maxAspectRatio, 3.0);
  BreastShape perturbed = frontRear();
  perturbed.perturbation = 0.2;
  perturbed.alphaRightDeg = 45;
  generateBreastMesh(perturbed, &info);
  EXPECT_GT(info.quality.minDihedralDegrees, 10.0);
  EXPECT_GT(info.quality.minVolume, 0.0);
}

// Conformity: every face of a tetrahedron is shared with exactly one other tetrahedron or
// lies on the boundary, and every boundary triangle is classified; no overlaps or gaps: the
// tetrahedra's volumes sum to the volume the boundary encloses (divergence theorem).
void expectConforming(const BreastShape& s, const std::string& what) {
  const TetMesh m = generateBreastMesh(s);
  std::map<std::array<int, 3>, int> faces;
  for (const auto& t : m.tets)
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> face{t[(f + 1) % 4], t[(f + 2) % 4], t[(f + 3) % 4]};
      std::sort(face.begin(), face.end());
      ++faces[face];
    }
  std::set<std::array<int, 3>> boundary;
  for (const auto& [face, count] : faces) {
    ASSERT_LE(count, 2) << what << ": a face of more than two tetrahedra";
    if (count == 1) boundary.insert(face);
  }
  std::set<std::array<int, 3>> classified;
  for (const char* region : {"skin", "chassaignac", "cutFaces"})
    for (auto tri : m.region(region).triangles) {
      std::sort(tri.begin(), tri.end());
      EXPECT_TRUE(classified.insert(tri).second) << what << ": " << region << " repeats a triangle";
    }
  EXPECT_EQ(classified, boundary) << what;
  double enclosed = 0;
  for (const auto& tri : m.boundaryTriangles())
    enclosed += mesh::areaVector(m, tri).dot(m.points.col(tri[0])) / 3;
  EXPECT_NEAR(m.totalVolume(), enclosed, 1e-12 * enclosed) << what;
  EXPECT_NEAR(m.totalVolume(), s.incisedVolume(),
              2.0 / std::pow(std::min(s.meridianSubdivisions, s.leftSubdivisions()), 2) * s.incisedVolume())
      << what;
  EXPECT_GT(m.quality().minVolume, 0.0) << what;
}

TEST(BreastGeometry, MeshIsConforming) {
  for (int n : {2, 3, 6, 11, 25}) {
    BreastShape s;
    s.meridianSubdivisions = n;
    expectConforming(s, "symmetric n = " + std::to_string(n));
    BreastShape rear = frontRear();
    rear.meridianSubdivisions = n;
    rear.rearInnerRadius = n > 3 ? 0.03 : 0;
    expectConforming(rear, "front + rear n = " + std::to_string(n));
    BreastShape asym = rear;
    asym.alphaLeftDeg = 15;
    asym.alphaRightDeg = 45;
    asym.rearRightDeg = 10;
    asym.perturbation = 0.2;
    expectConforming(asym, "asymmetric n = " + std::to_string(n));
  }
  BreastShape odd;
  odd.angularLayers = 17;
  expectConforming(odd, "17 layers");
  odd.angularLayers = 24;
  odd.meridianSubdivisions = 12;
  expectConforming(odd, "12 x 24 layers");
}

TEST(BreastGeometry, CoreNearTheAxisIsCoarsenedAgainstSlivers) {
  // One angular layer is Θ/layers, 5° at n = 25: merging layers near the axis keeps every
  // dihedral angle above 18° at every resolution (BreastGeometry warns below 10°; 21° measured).
  for (int n = 2; n <= 30; ++n) {
    BreastShape s;
    s.meridianSubdivisions = n;
    BreastMeshInfo info;
    const TetMesh m = generateBreastMesh(s, &info);
    EXPECT_GE(info.quality.minDihedralDegrees, 18.0) << "n = " << n;
    EXPECT_LE(info.quality.maxDihedralDegrees, 150.0) << "n = " << n;
    // The angle at the axis is one layer of column 1: between 20° and 90°.
    const double axisAngle = s.keptAngle() / info.axisLayers / kDeg;
    EXPECT_GE(axisAngle, 20.0) << "n = " << n;
    EXPECT_LE(axisAngle, 90.0) << "n = " << n;
    if (n >= 12) {
      EXPECT_LT(info.axisLayers, info.angularLayers / 2) << "n = " << n;
    }
    if (n == 25) {
      EXPECT_GT(m.tetCount(), 80000);
      EXPECT_LT(m.tetCount(), 130000);
    }
  }
  // With a rear cut up to the axis the merged layers keep the rear sectors' edges (13.4°
  // measured: the sectors' layers are up to twice as fine as the rest, never coarser); the
  // asymmetric perturbed shape (16.5° measured at n = 25).
  BreastShape rear = frontRear();
  rear.meridianSubdivisions = 20;
  BreastMeshInfo info;
  generateBreastMesh(rear, &info);
  EXPECT_GE(info.quality.minDihedralDegrees, 12.0);
  EXPECT_GT(info.coarseColumns, 0);
  BreastShape asym;
  asym.alphaLeftDeg = 15;
  asym.alphaRightDeg = 45;
  asym.perturbation = 0.2;
  for (int n : {6, 12, 25}) {
    asym.meridianSubdivisions = n;
    generateBreastMesh(asym, &info);
    EXPECT_GE(info.quality.minDihedralDegrees, 15.0) << "asymmetric n = " << n;
    EXPECT_GT(info.coarseColumns, 0) << "asymmetric n = " << n;
  }
}

using test::mirrorNodes;

std::set<std::array<int, 4>> mirroredTets(const TetMesh& m, const std::vector<int>& mirror, bool apply) {
  std::set<std::array<int, 4>> out;
  for (auto t : m.tets) {
    if (apply)
      for (int& g : t) g = mirror[g];
    std::sort(t.begin(), t.end());
    out.insert(t);
  }
  return out;
}

TEST(BreastGeometry, SymmetricShapeGetsAMirrorSymmetricMesh) {
  BreastShape rear = frontRear();
  rear.rearInnerRadius = 0.03;
  for (BreastShape s : {BreastShape{}, rear})
    for (int n : {6, 13}) {
      s.meridianSubdivisions = n;
      BreastMeshInfo info;
      const TetMesh m = generateBreastMesh(s, &info);
      EXPECT_EQ(info.angularLayers % 2, 0);
      const std::vector<int> mirror = mirrorNodes(m);
      ASSERT_EQ(std::count(mirror.begin(), mirror.end(), -1), 0) << "n = " << n;
      EXPECT_EQ(mirroredTets(m, mirror, true), mirroredTets(m, mirror, false)) << "n = " << n;
      // The regions map onto their mirror images.
      for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
               {"cutLeft", "cutRight"}, {"sutureLeft", "sutureRight"}, {"skin", "skin"}, {"back", "back"}}) {
        std::vector<int> image;
        for (int g : m.region(a).nodes) image.push_back(mirror[g]);
        std::sort(image.begin(), image.end());
        EXPECT_EQ(image, m.region(b).nodes) << a << " n = " << n;
      }
      if (s.hasRearCut()) {
        std::vector<int> image;
        for (int g : m.region("rearLeft").nodes) image.push_back(mirror[g]);
        std::sort(image.begin(), image.end());
        EXPECT_EQ(image, m.region("rearRight").nodes) << "n = " << n;
      }
    }
}

// Rim grading: the base nodes move to ρ = a (1 - g(1 - i/n)), g' = c (1/G + (1 - 1/G) min(2t, 1)),
// c = 1/(1 - (1 - 1/G)/4) (computed here from that definition, not from the generator), the
// axis does not move, and the mesh stays conforming, valid, mirror-symmetric and of the same
// volume to the chords' order. (The coarsening near the axis follows the graded column radii, so
// the node count may differ from the uniform mesh's.)
double gradedBaseRadius(double a, double G, double lB) {
  const double c = 1 / (1 - 0.5 * (1 - 1 / G) / 2), t = 1 - lB;
  const double g =
      t <= 0.5 ? c * (t / G + (1 - 1 / G) * t * t) : c * (0.5 / G + (1 - 1 / G) * 0.25 + (t - 0.5));
  return a * (1 - g);
}

TEST(BreastGeometry, RimGradingRefinesTheMeridianAtTheRim) {
  for (const BreastShape& base : {BreastShape{}, frontRear()})
    for (double G : {2.0, 3.0}) {
      BreastShape s = base;
      s.meridianSubdivisions = 12;
      BreastShape graded = s;
      graded.rimGrading = G;
      const TetMesh uniform = generateBreastMesh(s), m = generateBreastMesh(graded);
      // Distinct radii of the base line (the right cut face on the trunk plane), axis to rim.
      std::vector<double> radii;
      for (int g : m.region("baseLineRight").nodes) radii.push_back(rhoOf(m.points.col(g)));
      std::sort(radii.begin(), radii.end());
      ASSERT_EQ(radii.size(), 13u);
      const double a = s.baseRadius();
      for (int i = 0; i <= 12; ++i)
        EXPECT_NEAR(radii[i], gradedBaseRadius(a, G, i / 12.0), 1e-12) << "i = " << i;
      // The last meridian step at the rim is G/c times smaller than the uniform one.
      const double c = 1 / (1 - (1 - 1 / G) / 4);
      EXPECT_NEAR((radii[12] - radii[11]) / (a / 12), c * (1 / G + (1 - 1 / G) / 12), 1e-9);
      // The axis nodes (the first n + 1) do not move.
      for (int j = 0; j <= 12; ++j) EXPECT_NEAR((m.points.col(j) - uniform.points.col(j)).norm(), 0.0, 1e-15);
      expectConforming(graded, "rim grading " + std::to_string(G));
      const std::vector<int> mirror = mirrorNodes(m);
      EXPECT_EQ(std::count(mirror.begin(), mirror.end(), -1), 0);
      EXPECT_EQ(mirroredTets(m, mirror, true), mirroredTets(m, mirror, false));
    }
  BreastShape bad;
  bad.rimGrading = 0.5;
  const auto problems = shapeProblems(bad);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].first, "rimGrading");
}

TEST(BreastGeometry, RearFacesCoverTheirSectors) {
  // The rear faces are the base sectors φ in [αR, αR + βR], ρ in [r_in, a] (and the left one),
  // up to the chords of the rim, wherever the layers near the axis are merged.
  for (int n : {6, 20}) {
    BreastShape s = frontRear();
    s.meridianSubdivisions = n;
    s.rearRightDeg = 40;
    s.rearInnerRadius = 0.02;
    BreastMeshInfo info;
    const TetMesh m = generateBreastMesh(s, &info);
    const double a = s.baseRadius(), r = info.rearInnerRadius;
    for (const auto& [face, beta] : {std::pair{"rearRight", 40.0}, std::pair{"rearLeft", 30.0}}) {
      const double exact = 0.5 * beta * kDeg * (a * a - r * r);
      EXPECT_NEAR(mesh::surfaceArea(m, m.region(face).triangles), exact, 0.03 * exact)
          << face << " n = " << n;
    }
  }
}

// The (ρ, y) coordinates of a face's nodes, sorted: equal for matching faces.
std::vector<Vec2> faceSection(const TetMesh& m, const std::string& face) {
  std::vector<Vec2> out;
  for (int n : m.region(face).nodes) out.emplace_back(rhoOf(m.points.col(n)), m.points(1, n));
  std::sort(out.begin(), out.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  return out;
}
double largestMismatch(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double worst = 0;
  for (const Vec2& p : a) {
    double nearest = 1e9;
    for (const Vec2& q : b) nearest = std::min(nearest, (p - q).norm());
    worst = std::max(worst, nearest);
  }
  return worst;
}

TEST(BreastGeometry, PerturbationMakesTheCutFacesNonMatching) {
  BreastShape s;
  const TetMesh matching = generateBreastMesh(s);
  EXPECT_LT(largestMismatch(faceSection(matching, "cutLeft"), faceSection(matching, "cutRight")), 1e-12);
  s.perturbation = 0.2;
  const TetMesh perturbed = generateBreastMesh(s);
  const double step = s.radius / s.meridianSubdivisions;
  EXPECT_GT(largestMismatch(faceSection(perturbed, "cutLeft"), faceSection(perturbed, "cutRight")),
            0.02 * step);
  // Suture lines too (their nodes slide along the arc) but they stay on the sphere.
  std::vector<Vec2> left, right;
  for (int n : perturbed.region("sutureLeft").nodes)
    left.emplace_back(rhoOf(perturbed.points.col(n)), perturbed.points(1, n));
  for (int n : perturbed.region("sutureRight").nodes)
    right.emplace_back(rhoOf(perturbed.points.col(n)), perturbed.points(1, n));
  EXPECT_GT(largestMismatch(left, right), 0.02 * step);
  // Same seed, same mesh; another seed, another mesh.
  EXPECT_EQ(generateBreastMesh(s).points, perturbed.points);
  s.seed = 7;
  EXPECT_NE(generateBreastMesh(s).points, perturbed.points);
}

TEST(BreastGeometry, RearSectorsFollowTheirParameters) {
  BreastShape s = frontRear();
  s.rearRightDeg = 40;
  s.rearInnerRadius = 0.03;
  BreastMeshInfo info;
  const TetMesh m = generateBreastMesh(s, &info);
  EXPECT_DOUBLE_EQ(info.rearRightDeg, 40);
  EXPECT_GE(info.rearInnerRadius, 0.03);
  double maxPhi = -10, minRho = 1;
  for (int n : m.region("rearRight").nodes) {
    maxPhi = std::max(maxPhi, phiOf(m.points.col(n)));
    minRho = std::min(minRho, rhoOf(m.points.col(n)));
  }
  EXPECT_NEAR(maxPhi, (s.alphaRightDeg + 40) * kDeg, 1e-9);
  EXPECT_NEAR(minRho, info.rearInnerRadius, 1e-9);
  // The back keeps the nodes nearer the axis: it still holds the axis foot.
  const auto& back = m.region("back").nodes;
  EXPECT_TRUE(std::find(back.begin(), back.end(), 0) != back.end());
}

// A rear sector of one angular layer frees no node (they all lie on the cut face or on the
// fixed back's edge): the component says so; two layers free some and it does not.
TEST(BreastGeometry, WarnsWhenARearSectorSpansOneLayer) {
  auto warnings = [](const std::string& xml) {
    auto scene = loadSceneFromString(xml);
    scene->linkAndInit();
    int n = 0;
    for (const auto& message : scene->messageList())
      n += message.severity == Severity::Warning &&
           message.text.find("spans one angular layer") != std::string::npos;
    return n;
  };
  // 16 layers of 18.75 deg: 10 deg rounds up to one layer, 30 deg to two.
  EXPECT_EQ(warnings(R"(<Scene><BreastGeometry angularLayers="16" rearAngleLeft="10" rearAngleRight="30" )"
                     R"(rearInnerRadius="0"/></Scene>)"),
            1);
  EXPECT_EQ(warnings(R"(<Scene><BreastGeometry angularLayers="16" rearAngleLeft="30" rearAngleRight="30" )"
                     R"(rearInnerRadius="0"/></Scene>)"),
            0);
  // The automatic layers (32 of 9.4 deg at resolution 6) give a 10 deg sector two layers.
  EXPECT_EQ(
      warnings(
          R"(<Scene><BreastGeometry rearAngleLeft="10" rearAngleRight="30" rearInnerRadius="0"/></Scene>)"),
      0);
}

// Two resolutions: the halves meshed at n and 2n (or n/2) meet in a transition layer; the
// cut faces and suture lines then have different node counts, the mesh stays conforming.
std::vector<BreastShape> twoResolutionShapes() {
  std::vector<BreastShape> shapes;
  for (int left : {12, 3}) {
    BreastShape s;
    s.meridianSubdivisionsLeft = left;
    shapes.push_back(s);
    BreastShape rear = frontRear();
    rear.meridianSubdivisionsLeft = left;
    shapes.push_back(rear);
    BreastShape asym = rear;
    asym.alphaLeftDeg = 15;
    asym.alphaRightDeg = 45;
    asym.rearInnerRadius = 0.03;
    asym.perturbation = 0.2;
    shapes.push_back(asym);
  }
  return shapes;
}

TEST(BreastGeometry, TwoResolutionsMakeNonMatchingCutFaces) {
  for (const BreastShape& s : twoResolutionShapes()) {
    const std::string what = "left n = " + std::to_string(s.leftSubdivisions()) +
                             (s.hasRearCut() ? " rear" : "") + (s.perturbation > 0 ? " asymmetric" : "");
    expectConforming(s, what);
    BreastMeshInfo info;
    const TetMesh m = generateBreastMesh(s, &info);
    const int n = s.meridianSubdivisions, nL = s.leftSubdivisions();
    EXPECT_EQ(info.meridianSubdivisionsLeft, nL) << what;
    EXPECT_EQ(info.angularLayers, info.angularLayersRight + 1 + info.angularLayersLeft) << what;
    // The finer half has about twice the layers of the coarser one.
    const double layerRatio = double(info.angularLayersLeft) / info.angularLayersRight;
    EXPECT_NEAR(layerRatio, double(nL) / n, 0.35 * double(nL) / n) << what;
    // Suture lines: one edge per meridian layer of their half.
    EXPECT_EQ(m.region("sutureRight").edges.size(), size_t(n)) << what;
    EXPECT_EQ(m.region("sutureLeft").edges.size(), size_t(nL)) << what;
    // The left cut face is the finer (coarser) lattice: (nL+1)(nL+2)/2 nodes; the right one
    // the other lattice plus the finer axis' midpoints (the axis carries the finer nodes).
    const size_t latticeL = size_t(nL + 1) * (nL + 2) / 2, latticeR = size_t(n + 1) * (n + 2) / 2;
    EXPECT_EQ(m.region("cutLeft").nodes.size(), latticeL + (nL < n ? n - nL : 0)) << what;
    EXPECT_EQ(m.region("cutRight").nodes.size(), latticeR + (n < nL ? nL - n : 0)) << what;
    EXPECT_NE(m.region("cutLeft").nodes.size(), m.region("cutRight").nodes.size()) << what;
    EXPECT_NE(m.region("cutLeft").triangles.size(), m.region("cutRight").triangles.size()) << what;
    // Every region of the one-resolution mesh is there, the rear ones with a rear cut.
    for (const char* name : {"all", "skin", "back", "cutLeft", "cutRight", "cutFaces", "chassaignac", "axis",
                             "sutureLeft", "sutureRight", "baseLineLeft", "baseLineRight", "fold", "apex"}) {
      ASSERT_TRUE(m.hasRegion(name)) << what << " " << name;
      EXPECT_FALSE(m.region(name).nodes.empty()) << what << " " << name;
    }
    for (const char* name : {"rearLeft", "rearRight", "rearLineLeft", "rearLineRight"})
      EXPECT_EQ(m.hasRegion(name), s.hasRearCut()) << what << " " << name;
    // Curves are chains: the axis from A to the chest, the fold round the rim.
    for (const char* name : {"axis", "sutureLeft", "sutureRight", "fold", "baseLineLeft", "baseLineRight"})
      EXPECT_FALSE(mesh::singleChain(m.region(name)).closed) << what << " " << name;
    EXPECT_EQ(m.region("axis").edges.size(), size_t(std::max(n, nL))) << what;
    // Faces on their half-planes, skin on the sphere.
    for (int q : m.region("cutLeft").nodes)
      if (rhoOf(m.points.col(q)) > 1e-12) {
        EXPECT_NEAR(phiOf(m.points.col(q)), -s.alphaLeftDeg * kDeg, 1e-9) << what;
      }
    for (int q : m.region("cutRight").nodes)
      if (rhoOf(m.points.col(q)) > 1e-12) {
        EXPECT_NEAR(phiOf(m.points.col(q)), s.alphaRightDeg * kDeg, 1e-9) << what;
      }
    const Vec3 centre(0, -s.truncation, 0);
    for (int q : m.region("skin").nodes)
      EXPECT_NEAR((m.points.col(q) - centre).norm(), s.radius, 1e-12) << what;
    for (int q : m.region("fold").nodes) EXPECT_NEAR(rhoOf(m.points.col(q)), s.baseRadius(), 1e-12) << what;
    // Quality: the transition layer's cells are split from their centroid.
    std::printf("%s: %d tetrahedra, dihedral angles %.1f-%.1f deg, cut faces %zu / %zu nodes\n", what.c_str(),
                m.tetCount(), info.quality.minDihedralDegrees, info.quality.maxDihedralDegrees,
                m.region("cutLeft").nodes.size(), m.region("cutRight").nodes.size());
    EXPECT_GT(info.quality.minDihedralDegrees, 5.0) << what;
    EXPECT_LT(info.quality.maxDihedralDegrees, s.perturbation > 0 ? 175.0 : 170.0) << what;
    EXPECT_GT(info.quality.minVolume, 0.0) << what;
  }
}

TEST(BreastGeometry, TwoResolutionsComponentReportsAndRejects) {
  auto scene = loadSceneFromString(R"(<Scene><BreastGeometry name="breast" resolutionLeft="12"/></Scene>)");
  scene->linkAndInit();
  auto* geometry = dynamic_cast<BreastGeometry*>(scene->components().front());
  ASSERT_NE(geometry, nullptr);
  EXPECT_EQ(geometry->mesh().region("sutureLeft").edges.size(), 12u);
  EXPECT_EQ(geometry->mesh().region("sutureRight").edges.size(), 6u);
  bool reported = false;
  for (const auto& message : scene->messageList())
    reported |= message.text.find("two resolutions") != std::string::npos;
  EXPECT_TRUE(reported);
  for (const char* bad : {R"(<Scene><BreastGeometry resolution="6" resolutionLeft="9"/></Scene>)",
                          R"(<Scene><BreastGeometry resolution="5" resolutionLeft="2"/></Scene>)",
                          R"(<Scene><BreastGeometry resolutionLeft="12" angularLayers="16"/></Scene>)",
                          R"(<Scene><BreastGeometry resolutionLeft="12" rearAngleLeft="150"/></Scene>)"}) {
    EXPECT_THROW(loadSceneFromString(bad)->linkAndInit(), InputError) << bad;
  }
  // resolutionLeft = resolution is the one-resolution mesh.
  BreastShape same;
  same.meridianSubdivisionsLeft = same.meridianSubdivisions;
  EXPECT_EQ(generateBreastMesh(same).tetCount(), generateBreastMesh(BreastShape{}).tetCount());
  EXPECT_TRUE(same.mirrorSymmetric());
}

TEST(BreastGeometry, ComponentReportsAndRejectsBadInput) {
  auto scene =
      loadSceneFromString(R"(<Scene><BreastGeometry name="breast" alphaL="15" alphaR="45"/></Scene>)");
  scene->linkAndInit();
  auto* geometry = dynamic_cast<BreastGeometry*>(scene->components().front());
  ASSERT_NE(geometry, nullptr);
  EXPECT_GT(geometry->mesh().tetCount(), 1000);
  bool reportedDihedral = false;
  for (const auto& message : scene->messageList())
    reportedDihedral |= message.text.find("min dihedral") != std::string::npos;
  EXPECT_TRUE(reportedDihedral);

  for (const char* bad : {R"(<Scene><BreastGeometry radius="0.05" truncation="0.05"/></Scene>)",
                          R"(<Scene><BreastGeometry alphaL="130"/></Scene>)",
                          R"(<Scene><BreastGeometry rearAngleLeft="200" rearAngleRight="100"/></Scene>)",
                          R"(<Scene><BreastGeometry rearInnerRadius="0.5" rearAngleLeft="10"/></Scene>)",
                          R"(<Scene><BreastGeometry perturbation="0.5"/></Scene>)"}) {
    EXPECT_THROW(loadSceneFromString(bad)->linkAndInit(), InputError) << bad;
  }
}

// Grid sequencing's automatic level (MeshProvider::coarserMeshOverrides): half the layers, as
// a valid scene. Two resolutions keep their ratio of 2 (25 and 50 give 13 and 26, not 13 and
// 25, which the generator refuses), and angularLayers stays at least 3.
TEST(BreastGeometry, TheCoarserLevelHalvesTheLayersAndStaysValid) {
  auto overridesOf = [](const std::string& fields) {
    auto scene = loadSceneFromString("<Scene><BreastGeometry name=\"breast\" " + fields + "/></Scene>");
    return dynamic_cast<const MeshProvider*>(scene->root().component("breast"))->coarserMeshOverrides();
  };
  EXPECT_EQ(overridesOf("resolution=\"25\""), "breast.resolution=13");
  EXPECT_EQ(overridesOf("resolution=\"25\" resolutionLeft=\"50\""),
            "breast.resolution=13;breast.resolutionLeft=26");
  EXPECT_EQ(overridesOf("resolution=\"26\" resolutionLeft=\"13\""),
            "breast.resolution=14;breast.resolutionLeft=7");
  EXPECT_EQ(overridesOf("resolution=\"20\" resolutionLeft=\"20\""),
            "breast.resolution=10;breast.resolutionLeft=10");
  EXPECT_EQ(overridesOf("resolution=\"20\" angularLayers=\"4\""),
            "breast.resolution=10;breast.angularLayers=3");
  EXPECT_EQ(overridesOf("resolution=\"7\""), "");  // below 8: nothing coarser worth solving
  for (const char* fields :
       {"resolution=\"25\" resolutionLeft=\"50\"", "resolution=\"26\" resolutionLeft=\"13\"",
        "resolution=\"20\" angularLayers=\"4\""}) {
    auto coarse =
        loadSceneFromString("<Scene><BreastGeometry name=\"breast\" " + std::string(fields) + "/></Scene>");
    const CoarseLevel level = parseCoarseLevel(overridesOf(fields));
    for (const FieldOverride& o : level.overrides) applyOverride(*coarse, o);
    BreastShape shape;
    dynamic_cast<const BreastGeometry*>(coarse->root().component("breast"))->incision.applyTo(shape);
    EXPECT_TRUE(shapeProblems(shape).empty()) << fields << ": " << shapeProblems(shape).front().second;
  }
}

}  // namespace
}  // namespace sutura::breast
