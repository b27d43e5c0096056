// Pictures of the model for docs/model.md, drawn with the framework's SVG renderer from
// the generated meshes (written to <build>/breast_figures/; docs/model.md embeds PNG copies
// made with rsvg-convert). The test checks what the pictures must show.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "components/breast/BreastMeshGenerator.h"
#include "components/breast/WedgeClosingMap.h"
#include "framework/core/Messages.h"
#include "framework/core/RunContext.h"
#include "framework/core/SceneLoader.h"
#include "framework/io/SvgViewRenderer.h"
#include "framework/mechanics/mesh/CurveChains.h"
#include "framework/stage/MechanicalState.h"

namespace sutura::breast {
namespace {

std::vector<SvgPolyline> lines(const TetMesh& m, const Eigen::Matrix3Xd& points) {
  std::vector<SvgPolyline> out;
  auto add = [&](const std::string& region, const std::string& colour, const std::string& label) {
    if (!m.hasRegion(region)) return;
    SvgPolyline line;
    for (int n : mesh::singleChain(m.region(region)).nodes) line.points.push_back(points.col(n));
    line.colour = colour;
    line.label = label;
    out.push_back(line);
  };
  add("rearLineRight", "#2a9d3a", "rear lines");
  add("rearLineLeft", "#2a9d3a", "");
  add("axis", "#000000", "axis");
  add("fold", "#1f4fbf", "fold");
  add("sutureRight", "#c0142a", "gamma_R");
  add("sutureLeft", "#f07f00", "gamma_L");
  return out;
}

// Region code per boundary triangle: 0 skin, 1 back, 2 rear faces, 3 cut faces.
std::vector<double> regionCodes(const TetMesh& m, std::vector<std::array<int, 3>>& triangles) {
  std::vector<double> codes;
  auto add = [&](const std::string& region, double code) {
    if (!m.hasRegion(region)) return;
    for (const auto& t : m.region(region).triangles) {
      triangles.push_back(t);
      codes.push_back(code);
    }
  };
  add("skin", 0);
  add("back", 1);
  add("rearLeft", 2);
  add("rearRight", 2);
  add("cutFaces", 3);
  return codes;
}

// Regions coloured (0 skin, 1 back, 2 rear faces, 3 cut faces) or, without `regions`,
// the skin colour everywhere.
std::string draw(const TetMesh& m, const Eigen::Matrix3Xd& points, const SvgView& view,
                 const std::string& title, bool regions = false) {
  std::vector<std::array<int, 3>> triangles;
  SvgRenderOptions options;
  options.title = title;
  const std::vector<double> codes = regionCodes(m, triangles);
  if (regions) {
    options.triangleValues = codes;
    options.colourLabel = "0 skin 1 back 2 rear 3 cut";
    options.colourMin = 0;
    options.colourMax = 3;
  }
  options.widthPx = 760;
  options.heightPx = 560;
  options.cullBackFaces = true;
  options.pixelsPerMetre = 2400;  // the same scale in every picture
  return renderSvgView(points, triangles, view, lines(m, points), options);
}

void save(const std::string& name, const std::string& svg) {
  const std::filesystem::path folder = std::filesystem::path(SUTURA_BINARY_DIR) / "breast_figures";
  std::filesystem::create_directories(folder);
  std::ofstream(folder / name) << svg;
}

TEST(BreastFigures, DrawTheIncisedBreastAndItsClosingGuess) {
  BreastShape s;
  s.rearLeftDeg = s.rearRightDeg = 30;
  // automatic angular layers, as scenes/reduction_front_rear.xml
  const TetMesh m = generateBreastMesh(s);
  const SvgView rear{"rear", Vec3(0, 1, 0), Vec3(0, 0, 1)};
  const std::string front = draw(m, m.points, SvgView::frontal(), "front + rear incision: frontal view");
  const std::string back =
      draw(m, m.points, rear, "front + rear incision: seen from the chest (+x on the right)", true);
  const std::string side = draw(m, m.points, SvgView::lateral(), "front + rear incision: lateral view");
  for (const std::string* svg : {&front, &back, &side}) {
    EXPECT_NE(svg->find("<svg"), std::string::npos);
    EXPECT_NE(svg->find("gamma_R"), std::string::npos);
    EXPECT_NE(svg->find("<polygon"), std::string::npos);
  }
  EXPECT_NE(back.find("rear lines"), std::string::npos);
  save("geometry_frontal.svg", front);
  save("geometry_rear.svg", back);
  save("geometry_lateral.svg", side);

  BreastShape asym;
  asym.alphaLeftDeg = 15;
  asym.alphaRightDeg = 45;
  asym.perturbation = 0.2;
  asym.rearLeftDeg = asym.rearRightDeg = 30;  // the base released next to the cuts, as in the scene
  const TetMesh a = generateBreastMesh(asym);
  ClosingNodes nodes{a.region("cutLeft").nodes, a.region("cutRight").nodes, {}, {}};
  WedgeClosing closing{15, 45, 15, 0};
  closing.blendHeight = automaticBlendHeight(a, closing, nodes);
  const Vector x = closeWedge(a, closing, nodes);
  const Eigen::Matrix3Xd closed = Eigen::Map<const Eigen::Matrix3Xd>(x.data(), 3, a.nodeCount());
  // What the asymmetric pictures must show: the incised faces at φ = −αL = −15° and
  // φ = αR = 45° (off the axis), the closing guess with both faces on Πθ: x = tan θ z at
  // θ = 15°, and no tetrahedron inverted by it.
  const double deg = std::numbers::pi / 180;
  for (const auto& [region, phi] : {std::pair<std::string, double>{"cutLeft", -15}, {"cutRight", 45}}) {
    int offAxis = 0;
    for (int n : a.region(region).nodes) {
      const Vec3 p = a.points.col(n);
      if (std::hypot(p.x(), p.z()) < 1e-6) continue;
      ++offAxis;
      EXPECT_NEAR(angleAroundAxis(p) / deg, phi, 1e-9) << region << " node " << n;
      EXPECT_NEAR((closed(0, n) - std::tan(15 * deg) * closed(2, n)) * std::cos(15 * deg), 0.0, 1e-12)
          << region << " node " << n << " is not on the suture plane";
    }
    EXPECT_GT(offAxis, 10) << region;
  }
  EXPECT_GT(minJacobian(a, x), 0.0) << "the closing guess inverts a tetrahedron";
  const std::string incised = draw(a, a.points, SvgView::frontal(), "asymmetric 15/45: incised");
  const std::string guess =
      draw(a, closed, SvgView::frontal(), "asymmetric 15/45: closing guess, theta = 15");
  for (const std::string* svg : {&incised, &guess}) {
    EXPECT_NE(svg->find("<polygon"), std::string::npos);
    EXPECT_NE(svg->find("gamma_R"), std::string::npos);
    EXPECT_NE(svg->find("gamma_L"), std::string::npos);
  }
  EXPECT_NE(incised, guess);
  save("asymmetric_incised_frontal.svg", incised);
  save("asymmetric_guess_frontal.svg", guess);
}

// The paper's scenes (and the symmetric one on the Gmsh mesh), both stages: they converge,
// and the pictures of their results.
TEST(BreastFigures, PaperScenesRunAndArePictured) {
  const std::filesystem::path out = std::filesystem::path(SUTURA_BINARY_DIR) / "breast_figures" / "run";
  std::filesystem::create_directories(out);
  for (const std::string name : {"symmetric", "asymmetric", "front_rear", "symmetric_gmsh"}) {
    auto scene = loadScene(std::string(SUTURA_SOURCE_DIR) + "/scenes/reduction_" + name + ".xml");
    scene->linkAndInit();
    RunContext context(out, scene->messages());
    scene->run(context);
    EXPECT_TRUE(context.converged()) << name;
    const TetMesh& mesh = dynamic_cast<MeshProvider*>(scene->components().front())->mesh();
    const int apex = mesh.region("apex").nodes[0];
    for (const std::string stage : {"suture", "gravity"}) {
      auto states = scene->root().child(stage)->findComponent<MechanicalState>();
      ASSERT_EQ(states.size(), 1u);
      const MechanicalState& state = *states.front();
      ASSERT_TRUE(state.converged()) << name << " " << stage;
      EXPECT_GT(state.results().minJacobian, 0.0);
      const Eigen::Matrix3Xd x =
          Eigen::Map<const Eigen::Matrix3Xd>(state.positions().data(), 3, mesh.nodeCount());
      if (name == "symmetric") {  // a mirror-symmetric mesh: A stays in x = 0 to round-off
        EXPECT_NEAR(x(0, apex), 0.0, 1e-12) << stage << ": the symmetric case keeps A in x = 0";
      } else if (name == "symmetric_gmsh") {  // an unstructured mesh: symmetric to discretisation error
        EXPECT_NEAR(x(0, apex), 0.0, 1e-3) << stage << ": the symmetric case keeps A near x = 0";
      }
      if (stage == "gravity") {
        EXPECT_LT(x(2, apex), 0.0) << name << ": the nipple sinks when standing";
      }
      save(name + "_" + stage + "_frontal.svg",
           draw(mesh, x, SvgView::frontal(), name + ": after " + stage + ", frontal"));
      save(name + "_" + stage + "_lateral.svg",
           draw(mesh, x, SvgView::lateral(), name + ": after " + stage + ", lateral"));
      std::printf("%s %s: apex (%.4f, %.4f, %.4f) m, min det F %.3f, volume %.1f mL\n", name.c_str(),
                  stage.c_str(), x(0, apex), x(1, apex), x(2, apex), state.results().minJacobian, [&] {
                    TetMesh m = mesh;
                    m.points = x;
                    return m.totalVolume() * 1e6;
                  }());
    }
  }
}

}  // namespace
}  // namespace sutura::breast
