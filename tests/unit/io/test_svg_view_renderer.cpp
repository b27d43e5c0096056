// The SVG renderer draws far triangles first, lights faces turned to the light more,
// orients the frontal and lateral views as documented, and writes valid SVG that
// rsvg-convert can rasterise (pictures kept in the build folder to look at).
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "framework/base/Error.h"
#include "framework/io/SvgViewRenderer.h"

namespace sutura {
namespace {

struct Surface {
  Eigen::Matrix3Xd points;
  std::vector<std::array<int, 3>> triangles;
};

// Unit icosahedron refined `levels` times and pushed onto a sphere: outward triangles.
Surface sphere(double radius, Vec3 centre, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back((p[a] + p[b]) / 2);
      return mid[key] = static_cast<int>(p.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (auto [a, b, c] : f) {
      int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      g.push_back({a, ab, ca});
      g.push_back({b, bc, ab});
      g.push_back({c, ca, bc});
      g.push_back({ab, bc, ca});
    }
    f = g;
  }
  Surface s;
  s.points.resize(3, static_cast<long>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i)
    s.points.col(static_cast<long>(i)) = centre + radius * p[i].normalized();
  s.triangles = f;
  return s;
}

// Axis-aligned box, outward triangles.
Surface box(Vec3 lo, Vec3 hi) {
  Surface s;
  s.points.resize(3, 8);
  for (int i = 0; i < 8; ++i)
    s.points.col(i) = Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  s.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return s;
}

struct Drawn {
  std::vector<int> order;                 // triangle ids in document order
  std::map<int, std::string> fill;        // id -> fill colour
  std::map<int, std::vector<double>> xy;  // id -> screen coordinates
  int polylines = 0;
  bool polylinesAfterSurface = false;
  std::vector<std::string> texts;
};

Drawn parse(const std::string& svg) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  Drawn d;
  auto* root = doc.FirstChildElement("svg");
  EXPECT_NE(root, nullptr);
  if (!root) return d;
  bool seenSurface = false;
  for (auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    std::string name = e->Name();
    const char* id = e->Attribute("id");
    if (name == "g" && id && std::string(id) == "surface") {
      seenSurface = true;
      for (auto* p = e->FirstChildElement("polygon"); p; p = p->NextSiblingElement("polygon")) {
        int t = std::atoi(p->Attribute("id") + 1);
        d.order.push_back(t);
        d.fill[t] = p->Attribute("fill");
        std::string pts = p->Attribute("points");
        for (char& c : pts)
          if (c == ',') c = ' ';
        double v;
        int n = 0;
        const char* s = pts.c_str();
        while (std::sscanf(s, "%lf%n", &v, &n) == 1) {
          d.xy[t].push_back(v);
          s += n;
        }
      }
    }
    if (name == "g" && id && std::string(id) == "polylines") {
      d.polylinesAfterSurface = seenSurface;
      for (auto* p = e->FirstChildElement("polyline"); p; p = p->NextSiblingElement("polyline"))
        ++d.polylines;
    }
    if (name == "text" && e->GetText()) d.texts.push_back(e->GetText());
  }
  return d;
}

double brightness(const std::string& hex) {
  unsigned v = 0;
  std::sscanf(hex.c_str() + 1, "%6x", &v);
  return ((v >> 16) & 255) + ((v >> 8) & 255) + (v & 255);
}

bool hasText(const Drawn& d, const std::string& needle) {
  for (const auto& t : d.texts)
    if (t.find(needle) != std::string::npos) return true;
  return false;
}

// Two squares facing the viewer of the frontal view, one behind the other.
Surface twoSquares() {
  Surface s;
  s.points.resize(3, 8);
  // Near square (y = 0.1, closer to a viewer looking along -y) and far square (y = -0.1).
  s.points << -1, 1, 1, -1, -0.5, 0.5, 0.5, -0.5,  //
      0.1, 0.1, 0.1, 0.1, -0.1, -0.1, -0.1, -0.1,  //
      -1, -1, 1, 1, -0.5, -0.5, 0.5, 0.5;
  s.points *= 0.05;
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};  // near ones listed first
  return s;
}

TEST(SvgViewRenderer, PainterDrawsFarTrianglesFirst) {
  Surface s = twoSquares();
  Drawn d = parse(renderSvgView(s.points, s.triangles, SvgView::frontal(), {}));
  ASSERT_EQ(d.order.size(), 4u);
  // The far square (triangles 2, 3) comes before the near one in the document.
  EXPECT_EQ((std::vector<int>{d.order[0], d.order[1]}), (std::vector<int>{2, 3}));
  EXPECT_EQ((std::vector<int>{d.order[2], d.order[3]}), (std::vector<int>{0, 1}));
  // Seen from behind (looking along +y), the order flips.
  Drawn back = parse(renderSvgView(s.points, s.triangles, SvgView{"back", Vec3(0, 1, 0), Vec3(0, 0, 1)}, {}));
  EXPECT_EQ((std::vector<int>{back.order[0], back.order[1]}), (std::vector<int>{0, 1}));
}

TEST(SvgViewRenderer, PaintersOrderOfASphereIsSortedByDepth) {
  Surface s = sphere(0.05, Vec3(0, 0, 0), 2);
  auto order = paintersOrder(s.points, s.triangles, SvgView::lateral());
  ASSERT_EQ(order.size(), s.triangles.size());
  auto depth = [&](int t) {
    Vec3 c = Vec3::Zero();
    for (int n : s.triangles[t]) c += s.points.col(n);
    return c.x();  // lateral view looks along +x
  };
  for (std::size_t i = 1; i < order.size(); ++i) EXPECT_GE(depth(order[i - 1]), depth(order[i]));
}

TEST(SvgViewRenderer, FacesTurnedToTheLightAreBrighter) {
  Surface s = sphere(0.05, Vec3(0, 0, 0), 2);
  SvgRenderOptions o;
  o.light = Vec3(0, 0, 1);  // straight from the viewer
  Drawn d = parse(renderSvgView(s.points, s.triangles, SvgView::frontal(), {}, o));
  // The triangle whose normal points most toward the viewer (+y) is the brightest drawn.
  int front = 0, grazing = 0;
  double best = -2, worst = 2;
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    Vec3 c = Vec3::Zero();
    for (int n : s.triangles[t]) c += s.points.col(n);
    double facing = c.normalized().y();
    if (facing > best) best = facing, front = static_cast<int>(t);
    if (std::abs(facing) < worst) worst = std::abs(facing), grazing = static_cast<int>(t);
  }
  EXPECT_GT(brightness(d.fill.at(front)), brightness(d.fill.at(grazing)) + 150);
}

TEST(SvgViewRenderer, ViewsAreOrientedAsDocumented) {
  // Two small triangles: one at +x, one at +y, both high up (+z).
  Eigen::Matrix3Xd p(3, 6);
  p << 0.05, 0.051, 0.05, 0, 0.001, 0,  //
      0, 0, 0.001, 0.05, 0.05, 0.051,   //
      0.02, 0.02, 0.02, -0.02, -0.02, -0.02;
  std::vector<std::array<int, 3>> t = {{0, 1, 2}, {3, 4, 5}};
  Drawn frontal = parse(renderSvgView(p, t, SvgView::frontal(), {}));
  Drawn lateral = parse(renderSvgView(p, t, SvgView::lateral(), {}));
  // Frontal (looking along -y): +x appears on the left of the picture, +z up (smaller SVG y).
  EXPECT_LT(frontal.xy.at(0)[0], frontal.xy.at(1)[0]);
  EXPECT_LT(frontal.xy.at(0)[1], frontal.xy.at(1)[1]);
  // Lateral (looking along +x): +y (anterior) on the left, the chest on the right.
  EXPECT_GT(lateral.xy.at(0)[0], lateral.xy.at(1)[0]);
}

TEST(SvgViewRenderer, PolylinesScaleBarTitleAndWarningAreDrawn) {
  Surface s = sphere(0.08, Vec3(0, -0.03, 0), 2);
  SvgPolyline suture;
  for (int i = 0; i <= 20; ++i) {
    double a = -M_PI / 2 + i * M_PI / 40;
    suture.points.push_back(Vec3(0, -0.03 + 0.0801 * std::cos(a), 0.0801 * std::sin(a)));
  }
  suture.label = "suture line";
  SvgRenderOptions o;
  o.title = "sphere r = 80 mm";
  o.warning = "NOT CONVERGED";
  Drawn d = parse(renderSvgView(s.points, s.triangles, SvgView::frontal(), {suture}, o));
  EXPECT_EQ(d.polylines, 1);
  EXPECT_TRUE(d.polylinesAfterSurface);
  EXPECT_TRUE(hasText(d, "sphere r = 80 mm"));
  EXPECT_TRUE(hasText(d, "NOT CONVERGED"));
  EXPECT_TRUE(hasText(d, "suture line"));
  // Drawing about 0.17 m wide: the bar is the largest 1/2/5 x 10^k mm not above a quarter.
  EXPECT_TRUE(hasText(d, "20 mm") || hasText(d, "50 mm")) << "scale bar label";
}

TEST(SvgViewRenderer, ScaleBarLengthsAreRoundNumbers) {
  EXPECT_DOUBLE_EQ(niceScaleBarLength(0.2), 0.05);
  EXPECT_DOUBLE_EQ(niceScaleBarLength(0.1), 0.02);
  EXPECT_DOUBLE_EQ(niceScaleBarLength(0.03), 0.005);
  EXPECT_DOUBLE_EQ(niceScaleBarLength(0.004), 0.001);
  EXPECT_DOUBLE_EQ(niceScaleBarLength(4.0), 1.0);
}

TEST(SvgViewRenderer, FixedScaleKeepsPicturesComparable) {
  Surface small = sphere(0.02, Vec3::Zero(), 1), large = sphere(0.04, Vec3::Zero(), 1);
  SvgRenderOptions o;
  o.pixelsPerMetre = 4000;
  Drawn a = parse(renderSvgView(small.points, small.triangles, SvgView::frontal(), {}, o));
  Drawn b = parse(renderSvgView(large.points, large.triangles, SvgView::frontal(), {}, o));
  auto width = [](const Drawn& d) {
    double lo = 1e9, hi = -1e9;
    for (auto& [id, xy] : d.xy)
      for (std::size_t i = 0; i < xy.size(); i += 2) lo = std::min(lo, xy[i]), hi = std::max(hi, xy[i]);
    return hi - lo;
  };
  EXPECT_NEAR(width(a), 0.04 * 4000, 1.0);
  EXPECT_NEAR(width(b), 0.08 * 4000, 1.0);
}

TEST(SvgViewRenderer, BadInputIsRefused) {
  Surface s = box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_THROW(renderSvgView(s.points, {{0, 1, 8}}, SvgView::frontal(), {}), InputError);
  SvgRenderOptions o;
  o.triangleValues = {1, 2};
  EXPECT_THROW(renderSvgView(s.points, s.triangles, SvgView::frontal(), {}, o), InputError);
  EXPECT_THROW(renderSvgView(s.points, s.triangles, SvgView{"zero", Vec3::Zero(), Vec3(0, 0, 1)}, {}),
               InputError);
  EXPECT_THROW(renderSvgView(s.points, s.triangles, SvgView{"parallel", Vec3(0, 0, 1), Vec3(0, 0, 1)}, {}),
               InputError);
  Eigen::Matrix3Xd bad = s.points;
  bad(0, 0) = INFINITY;
  EXPECT_THROW(renderSvgView(bad, s.triangles, SvgView::frontal(), {}), InputError);
}

// Writes the pictures people look at; rasterises them when rsvg-convert is installed.
TEST(SvgViewRenderer, SampleSphereAndBoxPicturesRasterise) {
  namespace fs = std::filesystem;
  fs::path folder = fs::path(SUTURA_BINARY_DIR) / "test-output" / "svg";
  fs::create_directories(folder);
  Surface ball = sphere(0.06, Vec3(0, 0.02, 0), 3);
  Surface block = box(Vec3(0.07, -0.04, -0.06), Vec3(0.13, 0.04, 0.0));
  Surface both = ball;
  both.points.conservativeResize(3, ball.points.cols() + block.points.cols());
  both.points.rightCols(block.points.cols()) = block.points;
  for (auto tri : block.triangles) {
    for (int& n : tri) n += static_cast<int>(ball.points.cols());
    both.triangles.push_back(tri);
  }
  SvgPolyline equator;
  for (int i = 0; i <= 64; ++i)
    equator.points.push_back(
        Vec3(0.0605 * std::cos(i * M_PI / 32), 0.02 + 0.0605 * std::sin(i * M_PI / 32), 0));
  equator.label = "equator";
  std::vector<std::string> files;
  for (const SvgView& view : {SvgView::frontal(), SvgView::lateral()}) {
    SvgRenderOptions o;
    o.title = "sphere r = 60 mm and box, " + view.name;
    std::string path = (folder / ("sphere_box_" + view.name + ".svg")).string();
    std::ofstream(path) << renderSvgView(both.points, both.triangles, view, {equator}, o);
    files.push_back(path);
  }
  SvgRenderOptions coloured;
  coloured.title = "height colour map";
  coloured.colourLabel = "z (m)";
  for (const auto& tri : ball.triangles)
    coloured.triangleValues.push_back(
        (ball.points.col(tri[0]) + ball.points.col(tri[1]) + ball.points.col(tri[2])).z() / 3);
  std::string path = (folder / "sphere_colourmap.svg").string();
  std::ofstream(path) << renderSvgView(ball.points, ball.triangles, SvgView::frontal(), {}, coloured);
  files.push_back(path);

  if (std::system("command -v rsvg-convert > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "rsvg-convert not installed";
  for (const auto& f : files) {
    std::string png = f.substr(0, f.size() - 4) + ".png";
    std::string command = "rsvg-convert -o '" + png + "' '" + f + "' 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    EXPECT_GT(fs::file_size(png), 1000u);
  }
}

TEST(SvgViewRenderer, LongWarningIsWrappedToThePicture) {
  Surface s = twoSquares();
  SvgRenderOptions o;
  o.widthPx = 400;
  o.warning =
      "NOT CONVERGED: " + std::string(
                              "stopped after 200 iterations: residual 1.234e-03 N (tolerance 1.000e-08 N), "
                              "strategy energy, linear solver cholmod, 17 factorisations, 183 steps by CG");
  Drawn d = parse(renderSvgView(s.points, s.triangles, SvgView::frontal(), {}, o));
  ASSERT_FALSE(d.texts.empty());
  bool head = false;
  for (const auto& t : d.texts) {
    head = head || t == "NOT CONVERGED";
    // 13 px sans-serif is about 7 px a character: every line fits in 400 px
    EXPECT_LE(t.size() * 7.0, 400.0) << t;
  }
  EXPECT_TRUE(head) << "NOT CONVERGED on a line of its own";
  EXPECT_TRUE(hasText(d, "stopped after 200"));
  EXPECT_TRUE(hasText(d, "cholmod"));
}

TEST(SvgViewRenderer, WrapCutsAtSpacesAndLimitsLines) {
  EXPECT_EQ(wrapSvgText("a bb ccc dddd", 6), (std::vector<std::string>{"a bb", "ccc", "dddd"}));
  EXPECT_EQ(wrapSvgText("abcdefghij", 4), (std::vector<std::string>{"abcd", "efgh", "ij"}));
  const auto two = wrapSvgText("one two three four five six", 9, 2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two.back().substr(two.back().size() - 3), "...");
}

}  // namespace
}  // namespace sutura
