// Two independent mesh families: each paper scene solved on the generated mesh
// (<BreastGeometry>, structured, refined by `resolution`) and on a Gmsh mesh of the same
// geometry (tools/study/geometries/<scene>.geo, unstructured, refined by the size h),
// at several refinements each. Per stage: each family's successive-refinement changes,
// the cross-family differences at each refinement pair (whole displacement field
// interpolated at the other family's nodes, apex, projection, volume, suture-line length,
// energy), observed orders and Richardson values per family, and where in the body the
// families differ (RMS difference per azimuth sector). Gmsh is run at study time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <utility>

#include "components/breast/WedgeClosingMap.h"
#include "tools/study/ConvergenceOrder.h"
#include "tools/study/FieldComparison.h"
#include "tools/study/Studies.h"
#include "tools/study/StudyRun.h"
#include "tools/study/StudyTables.h"
#include "tools/study/SvgLinePlot.h"

namespace sutura::study {
namespace {

namespace fs = std::filesystem;

std::string readText(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A BreastGeometry attribute of the scene file ("" when absent).
std::string geometryAttribute(const std::string& xml, const std::string& name) {
  const std::regex geometry(R"(<BreastGeometry\b[^>]*>)");
  std::smatch element;
  if (!std::regex_search(xml, element, geometry)) return "";
  const std::string e = element.str();
  const std::regex attribute("\\b" + name + "=\"([^\"]*)\"");
  std::smatch m;
  if (!std::regex_search(e, m, attribute)) return "";
  return m[1].str();
}

// The scene with its <BreastGeometry name="breast" .../> replaced by a Gmsh mesh of the
// same name, and the links to the geometry's angles replaced by their values.
std::string gmshScene(const std::string& xml, const std::string& mshFile) {
  const std::regex geometry(R"(<BreastGeometry\b[^>]*/>)");
  std::string out =
      std::regex_replace(xml, geometry, "<GmshLoader name=\"breast\" file=\"" + mshFile + "\"/>",
                         std::regex_constants::format_first_only);
  for (const std::string field : {"alphaL", "alphaR"}) {
    const std::string value = geometryAttribute(xml, field);
    if (value.empty()) throw std::runtime_error("the scene's BreastGeometry has no " + field);
    out = std::regex_replace(out, std::regex("@/breast\\." + field), value);
  }
  return out;
}

// Runs gmsh for the geometry at size h (m), graded to h / grade at the singular lines
// (grade 1: uniform), into `msh` unless it is there already.
// A mesh made earlier is kept unless a geometry file beside `geo` (it includes them) is newer.
bool meshIsCurrent(const std::string& geo, const std::string& msh) {
  if (!fs::exists(msh)) return false;
  const auto made = fs::last_write_time(msh);
  for (const auto& entry : fs::directory_iterator(fs::path(geo).parent_path()))
    if (entry.path().extension() == ".geo" && entry.last_write_time() > made) return false;
  return true;
}

void meshWithGmsh(const std::string& geo, double h, double grade, const std::string& msh) {
  if (meshIsCurrent(geo, msh)) return;
  char size[64];
  std::snprintf(size, sizeof size, "%.6g -setnumber grade %.6g", h, grade);
  const std::string temp = msh + ".part.msh";
  const std::string command = "gmsh -3 -format msh41 -setnumber h " + std::string(size) + " '" + geo +
                              "' -o '" + temp + "' > '" + msh + ".log' 2>&1";
  std::fprintf(stderr, "sutura-study: %s\n", command.c_str());
  if (std::system(command.c_str()) != 0 || !fs::exists(temp))
    throw std::runtime_error("gmsh failed (" + command + "); is gmsh installed? (apt-get install gmsh)");
  fs::rename(temp, msh);
}

double mm(double m) { return 1e3 * m; }

struct Level {
  std::string label;      // "res 8" or "h 8 mm"
  double refinement = 0;  // n with h ∝ 1/n: the resolution, or 1/h
  int sectorLayers = -1;  // generated family: angular layers across the released sector
  RunResult run;
};

struct Family {
  std::string name;
  std::vector<Level> levels;
};

double sutureLength(const StageNumbers& s) { return s.sutureLeft ? s.sutureLeft->length : NAN; }

Vector displacement(const StageNumbers& s) { return s.positions - s.restPositions; }

double rmsNorm(const Vector& u) {
  const Eigen::Index n = u.size() / 3;
  return n ? std::sqrt(u.squaredNorm() / n) : 0.0;
}

// Angular layers of the generated mesh across the released sector rearRight: distinct
// azimuths of its off-axis nodes, minus one.
int sectorLayers(const TetMesh& m) {
  if (!m.hasRegion("rearRight")) return -1;
  std::set<long long> angles;
  for (int n : m.region("rearRight").nodes) {
    const Vec3 p = m.points.col(n);
    if (std::hypot(p.x(), p.z()) < 1e-6) continue;
    angles.insert(std::llround(breast::angleAroundAxis(p) * 180 / std::numbers::pi * 1e4));
  }
  return angles.empty() ? -1 : static_cast<int>(angles.size()) - 1;
}

// The field difference of stage `stage` between two runs: A's nodes, B interpolated.
std::optional<FieldDifference> fieldDifference(const RunResult& a, const RunResult& b,
                                               const std::string& stage) {
  const StageNumbers *sa = a.stage(stage), *sb = b.stage(stage);
  if (!sa || !sb) return std::nullopt;
  return compareFields(a.originalMesh, displacement(*sa), b.originalMesh, displacement(*sb));
}

std::string fieldCells(const std::optional<FieldDifference>& d) {
  if (!d) return "n/a | n/a | n/a";
  const double scale = d->rmsMagnitude;
  return fmt("%.3f", mm(d->rmsDifference)) + " | " +
         fmt("%.2f %%", scale > 0 ? 100 * d->rmsDifference / scale : NAN) + " | " +
         fmt("%.3f", mm(d->maxDifference));
}

std::vector<std::string> splitCells(const std::string& joined) {
  std::vector<std::string> out;
  std::stringstream s(joined);
  std::string cell;
  while (std::getline(s, cell, '|')) {
    const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return out;
}

std::string levelsTable(const Family& f, const std::string& stage) {
  std::vector<std::vector<std::string>> rows;
  for (const Level& l : f.levels) {
    const StageNumbers* s = l.run.stage(stage);
    if (!s) {
      rows.push_back({l.label, "failed: " + l.run.error});
      continue;
    }
    const Vec3 u = s->apex - s->apexRest;
    rows.push_back(
        {l.label, std::to_string(s->tets), l.sectorLayers >= 0 ? std::to_string(l.sectorLayers) : "-",
         s->converged ? "yes" : "**NO**", std::to_string(s->iterations), fmt("%.1f", s->seconds),
         fmt("%.2f", mm(u.x())) + ", " + fmt("%.2f", mm(u.y())) + ", " + fmt("%.2f", mm(u.z())),
         fmt("%.3f", mm(rmsNorm(displacement(*s)))), fmt("%.2f", mm(s->projection)),
         fmt("%.2f", mm(sutureLength(*s))), fmt("%.2f", s->volumeAfter * 1e6), fmt("%.5f", s->energy)});
  }
  return markdownTable({"mesh", "tets", "sector layers", "converged", "iter", "time s", "apex u (x, y, z) mm",
                        "RMS u mm", "projection mm", "suture L mm", "volume mL", "energy J"},
                       rows);
}

// Apex distance (mm), then projection, suture-line length, volume and energy of b against a (%).
void appendShapeDifferences(std::vector<std::string>& row, const StageNumbers& a, const StageNumbers& b) {
  row.push_back(fmt("%.3f", mm((b.apex - a.apex).norm())));
  row.push_back(percent(b.projection, a.projection));
  row.push_back(percent(sutureLength(b), sutureLength(a)));
  row.push_back(percent(b.volumeAfter, a.volumeAfter));
  row.push_back(percent(b.energy, a.energy));
}

std::string successiveTable(const Family& f, const std::string& stage) {
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 1; i < f.levels.size(); ++i) {
    const Level &a = f.levels[i - 1], &b = f.levels[i];
    const StageNumbers *sa = a.run.stage(stage), *sb = b.run.stage(stage);
    if (!sa || !sb) continue;
    std::vector<std::string> row = {a.label + " → " + b.label};
    for (auto& c : splitCells(fieldCells(fieldDifference(a.run, b.run, stage)))) row.push_back(c);
    appendShapeDifferences(row, *sa, *sb);
    rows.push_back(row);
  }
  return markdownTable({"refinement", "field RMS Δ mm", "field RMS Δ / RMS u", "field max Δ mm", "apex Δ mm",
                        "projection", "suture L", "volume", "energy"},
                       rows);
}

std::string crossTable(const Family& gen, const Family& gmsh, const std::string& stage) {
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < std::min(gen.levels.size(), gmsh.levels.size()); ++i) {
    const Level &a = gen.levels[i], &b = gmsh.levels[i];
    const StageNumbers *sa = a.run.stage(stage), *sb = b.run.stage(stage);
    if (!sa || !sb) continue;
    std::vector<std::string> row = {a.label + " / " + b.label};
    // At the Gmsh nodes (generated field interpolated), then at the generated nodes.
    for (auto& c : splitCells(fieldCells(fieldDifference(b.run, a.run, stage)))) row.push_back(c);
    const auto back = fieldDifference(a.run, b.run, stage);
    row.push_back(back && back->rmsMagnitude > 0
                      ? fmt("%.2f %%", 100 * back->rmsDifference / back->rmsMagnitude)
                      : "n/a");
    appendShapeDifferences(row, *sa, *sb);
    rows.push_back(row);
  }
  return markdownTable(
      {"generated / Gmsh", "field RMS Δ mm", "field RMS Δ / RMS u", "field max Δ mm",
       "RMS Δ / RMS u at generated nodes", "apex Δ mm", "projection", "suture L", "volume", "energy"},
      rows);
}

struct Quantity {
  const char* name;
  double scale;
  const char* pattern;
  double (*of)(const StageNumbers&);
};

const Quantity kQuantities[] = {
    {"apex u_x mm", 1e3, "%.3f", [](const StageNumbers& s) { return s.apex.x() - s.apexRest.x(); }},
    {"apex u_y mm", 1e3, "%.3f", [](const StageNumbers& s) { return s.apex.y() - s.apexRest.y(); }},
    {"apex u_z mm", 1e3, "%.3f", [](const StageNumbers& s) { return s.apex.z() - s.apexRest.z(); }},
    {"RMS u mm", 1e3, "%.4f", [](const StageNumbers& s) { return rmsNorm(displacement(s)); }},
    {"projection mm", 1e3, "%.3f", [](const StageNumbers& s) { return s.projection; }},
    {"suture L mm", 1e3, "%.3f", [](const StageNumbers& s) { return sutureLength(s); }},
    {"volume mL", 1e6, "%.2f", [](const StageNumbers& s) { return s.volumeAfter; }},
    {"energy J", 1, "%.6f", [](const StageNumbers& s) { return s.energy; }},
};

// Observed orders and Richardson values of each family (three finest levels), side by side.
std::string ordersTable(const Family& gen, const Family& gmsh, const std::string& stage) {
  auto of = [&](const Family& f, const Quantity& q, double& finest) -> std::pair<std::string, std::string> {
    finest = NAN;
    if (f.levels.size() < 3) return {"n/a", "n/a"};
    const Level &l1 = f.levels[f.levels.size() - 3], &l2 = f.levels[f.levels.size() - 2],
                &l3 = f.levels.back();
    const StageNumbers *s1 = l1.run.stage(stage), *s2 = l2.run.stage(stage), *s3 = l3.run.stage(stage);
    if (!s1 || !s2 || !s3) return {"n/a", "n/a"};
    finest = q.scale * q.of(*s3);
    const ObservedOrder o = observedOrder(l1.refinement, q.scale * q.of(*s1), l2.refinement,
                                          q.scale * q.of(*s2), l3.refinement, finest);
    if (!o.valid) return {o.reason, "n/a"};
    return {fmt("%.2f", o.order), fmt(q.pattern, o.extrapolated)};
  };
  std::vector<std::vector<std::string>> rows;
  for (const Quantity& q : kQuantities) {
    double fa = NAN, fb = NAN;
    const auto [pa, ra] = of(gen, q, fa);
    const auto [pb, rb] = of(gmsh, q, fb);
    rows.push_back({q.name, fmt(q.pattern, fa), pa, ra, fmt(q.pattern, fb), pb, rb});
  }
  return markdownTable(
      {"quantity", "generated finest", "order p", "Richardson q∞", "Gmsh finest", "order p", "Richardson q∞"},
      rows);
}

// Where the finest pair differs: RMS of the difference at the Gmsh nodes per 30° of
// azimuth φ around the y axis (φ from −z, positive towards −x: the right cut face at
// +αR), and per depth (skin nodes vs the others).
std::string whereTable(const Family& gen, const Family& gmsh, const std::string& stage) {
  if (gen.levels.empty() || gmsh.levels.empty()) return "";
  const RunResult &a = gmsh.levels.back().run, &b = gen.levels.back().run;
  const StageNumbers *sa = a.stage(stage), *sb = b.stage(stage);
  if (!sa || !sb) return "";
  const Eigen::Matrix3Xd& points = a.originalMesh.points;
  const Vector ub = interpolateField(b.originalMesh, displacement(*sb), points);
  const Vector ua = displacement(*sa);
  std::map<int, std::pair<double, int>> byAngle;  // bin start (deg) -> sum of squares, count
  std::map<int, double> byAngleU;
  double skinSum = 0, innerSum = 0;
  int skinCount = 0, innerCount = 0;
  std::vector<char> onSkin(points.cols(), 0);
  if (a.originalMesh.hasRegion("skin"))
    for (int n : a.originalMesh.region("skin").nodes) onSkin[n] = 1;
  for (Eigen::Index n = 0; n < points.cols(); ++n) {
    const double d2 = (ua.segment<3>(3 * n) - ub.segment<3>(3 * n)).squaredNorm();
    const Vec3 p = points.col(n);
    const double phi =
        std::hypot(p.x(), p.z()) < 1e-6 ? 0 : breast::angleAroundAxis(p) * 180 / std::numbers::pi;
    const int bin = static_cast<int>(std::floor(phi / 30.0)) * 30;
    byAngle[bin].first += d2;
    byAngle[bin].second += 1;
    byAngleU[bin] += ua.segment<3>(3 * n).squaredNorm();
    (onSkin[n] ? skinSum : innerSum) += d2;
    ++(onSkin[n] ? skinCount : innerCount);
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& [bin, sc] : byAngle)
    rows.push_back({std::to_string(bin) + "° to " + std::to_string(bin + 30) + "°", std::to_string(sc.second),
                    fmt("%.3f", mm(std::sqrt(sc.first / sc.second))),
                    fmt("%.3f", mm(std::sqrt(byAngleU[bin] / sc.second)))});
  std::string out = markdownTable({"azimuth φ", "Gmsh nodes", "RMS Δ mm", "RMS u mm"}, rows);
  // By distance from the rim circle (ρ = base radius, y = 0: the fixed-to-sliding edge
  // runs along it) and from the apex (the pole of the generated mesh).
  double rim = 0, top = 0;
  for (Eigen::Index n = 0; n < points.cols(); ++n) {
    const Vec3 p = points.col(n);
    if (std::abs(p.y()) < 1e-9) rim = std::max(rim, std::hypot(p.x(), p.z()));
    top = std::max(top, p.y());
  }
  auto binned = [&](const char* title, const std::vector<double>& edgesMm, auto distance) {
    std::vector<double> sum(edgesMm.size(), 0), sumU(edgesMm.size(), 0);
    std::vector<int> count(edgesMm.size(), 0);
    for (Eigen::Index n = 0; n < points.cols(); ++n) {
      const double d = mm(distance(Vec3(points.col(n))));
      size_t b = edgesMm.size() - 1;
      while (b > 0 && d < edgesMm[b]) --b;
      sum[b] += (ua.segment<3>(3 * n) - ub.segment<3>(3 * n)).squaredNorm();
      sumU[b] += ua.segment<3>(3 * n).squaredNorm();
      ++count[b];
    }
    std::vector<std::vector<std::string>> r;
    for (size_t b = 0; b < edgesMm.size(); ++b) {
      if (!count[b]) continue;
      const std::string range = b + 1 < edgesMm.size()
                                    ? fmt("%.0f", edgesMm[b]) + " to " + fmt("%.0f", edgesMm[b + 1]) + " mm"
                                    : "≥ " + fmt("%.0f", edgesMm[b]) + " mm";
      r.push_back({range, std::to_string(count[b]), fmt("%.3f", mm(std::sqrt(sum[b] / count[b]))),
                   fmt("%.3f", mm(std::sqrt(sumU[b] / count[b])))});
    }
    return "\n" + markdownTable({title, "Gmsh nodes", "RMS Δ mm", "RMS u mm"}, r);
  };
  out += binned("distance from the rim", {0, 5, 10, 20, 40},
                [&](const Vec3& p) { return std::hypot(std::hypot(p.x(), p.z()) - rim, p.y()); });
  out += binned("distance from the apex", {0, 5, 10, 20, 40},
                [&](const Vec3& p) { return std::hypot(std::hypot(p.x(), p.z()), p.y() - top); });
  out += "\nSkin nodes: RMS Δ " + fmt("%.3f", mm(std::sqrt(skinSum / std::max(1, skinCount)))) + " mm (" +
         std::to_string(skinCount) +
         " nodes); the others: " + fmt("%.3f", mm(std::sqrt(innerSum / std::max(1, innerCount)))) + " mm (" +
         std::to_string(innerCount) + " nodes).\n";
  return out;
}

// Each family's three finest fields interpolated at the finest Gmsh nodes and extrapolated
// node by node, u∞ = u3 + (u3 - u2) h3^p / (h2^p - h3^p), with the order p that the RMS of
// the successive differences there shows (‖u2 - u1‖ / ‖u3 - u2‖ = (h1^p - h2^p) / (h2^p - h3^p),
// h = 1 / refinement). Says how far each finest field is from its own limit and whether the
// two limits agree: a difference of the finest pair that is the sum of two discretisation
// errors, or two families converging to different answers.
struct Extrapolation {
  bool valid = false;
  double order = NAN;
  Vector limit, finest;
};

double rmsOf(const Vector& v) { return rmsNorm(v); }

Extrapolation extrapolate(const Family& f, const std::string& stage, const Eigen::Matrix3Xd& points) {
  Extrapolation e;
  if (f.levels.size() < 3) return e;
  std::vector<Vector> u;
  std::vector<double> h;
  for (size_t i = f.levels.size() - 3; i < f.levels.size(); ++i) {
    const StageNumbers* st = f.levels[i].run.stage(stage);
    if (!st) return e;
    u.push_back(interpolateField(f.levels[i].run.originalMesh, displacement(*st), points));
    h.push_back(1 / f.levels[i].refinement);
  }
  const double d12 = rmsOf(u[1] - u[0]), d23 = rmsOf(u[2] - u[1]);
  if (!(d23 > 0) || !(d12 > d23)) return e;
  auto ratio = [&](double p) {
    return (std::pow(h[0], p) - std::pow(h[1], p)) / (std::pow(h[1], p) - std::pow(h[2], p));
  };
  const double wanted = d12 / d23;
  double lo = 0.05, hi = 8;
  if (!(ratio(lo) < wanted && ratio(hi) > wanted)) return e;
  for (int k = 0; k < 100; ++k) (ratio(0.5 * (lo + hi)) < wanted ? lo : hi) = 0.5 * (lo + hi);
  e.order = 0.5 * (lo + hi);
  const double c = std::pow(h[2], e.order) / (std::pow(h[1], e.order) - std::pow(h[2], e.order));
  e.finest = u[2];
  e.limit = u[2] + c * (u[2] - u[1]);
  e.valid = true;
  return e;
}

std::string extrapolatedTable(const Family& gen, const Family& gmsh, const std::string& stage) {
  if (gmsh.levels.empty()) return "";
  const StageNumbers* last = gmsh.levels.back().run.stage(stage);
  if (!last) return "";
  const Eigen::Matrix3Xd& points = gmsh.levels.back().run.originalMesh.points;
  const Extrapolation a = extrapolate(gen, stage, points), b = extrapolate(gmsh, stage, points);
  const double scale = rmsOf(displacement(*last));
  auto rel = [&](const Vector& v) { return fmt("%.2f %%", 100 * rmsOf(v) / scale); };
  std::vector<std::vector<std::string>> rows;
  for (const auto& [name, e] : {std::pair<std::string, const Extrapolation&>{"generated", a}, {"Gmsh", b}})
    rows.push_back({name, e.valid ? fmt("%.2f", e.order) : "n/a", e.valid ? rel(e.finest - e.limit) : "n/a"});
  std::string out =
      markdownTable({"family", "field order p", "finest field − its limit (RMS / RMS u)"}, rows);
  if (a.valid && b.valid)
    out += "\nLimits against each other: RMS " + rel(a.limit - b.limit) +
           "; finest fields against each other " + rel(a.finest - b.finest) +
           " (at the finest Gmsh nodes).\n";
  else
    out += "\nNo extrapolation (the successive differences do not fall).\n";
  return out;
}

// Field RMS differences (% of RMS u) against thousands of tetrahedra: the cross-family
// difference pair by pair (x: the generated mesh's tets) and each family's successive change
// (x: the finer mesh's tets).
void addPlotSeries(PlotPanel& panel, const std::string& stem, const std::string& colour, const Family& gen,
                   const Family& gmsh, const std::string& stage) {
  auto tets = [&](const Level& l) {
    const StageNumbers* s = l.run.stage(stage);
    return s ? s->tets / 1000.0 : NAN;
  };
  auto relative = [](const std::optional<FieldDifference>& d) {
    return d && d->rmsMagnitude > 0 ? 100 * d->rmsDifference / d->rmsMagnitude : NAN;
  };
  const std::string name = stem.rfind("reduction_", 0) == 0 ? stem.substr(10) : stem;
  PlotSeries cross{name + " gen/Gmsh", colour, false, {}, {}};
  for (size_t i = 0; i < std::min(gen.levels.size(), gmsh.levels.size()); ++i) {
    const double y = relative(fieldDifference(gmsh.levels[i].run, gen.levels[i].run, stage));
    if (std::isfinite(y)) cross.x.push_back(tets(gen.levels[i])), cross.y.push_back(y);
  }
  panel.series.push_back(cross);
  for (const Family* f : {&gen, &gmsh}) {
    PlotSeries own{name + (f == &gen ? " gen" : " Gmsh"), colour, true, {}, {}};
    for (size_t i = 1; i < f->levels.size(); ++i) {
      const double y = relative(fieldDifference(f->levels[i - 1].run, f->levels[i].run, stage));
      if (std::isfinite(y)) own.x.push_back(tets(f->levels[i])), own.y.push_back(y);
    }
    if (f == &gmsh)
      own.colour = colour == "#1f77b4" ? "#aec7e8" : colour == "#d62728" ? "#ff9896" : "#98df8a";
    panel.series.push_back(own);
  }
}

}  // namespace

int runFamiliesStudy(const StudyOptions& options, const std::string& command) {
  std::vector<std::string> scenes = options.scenes;
  if (scenes.empty())
    scenes = {"scenes/reduction_symmetric.xml", "scenes/reduction_asymmetric.xml",
              "scenes/reduction_front_rear.xml"};
  std::vector<int> resolutions =
      options.resolutions.empty() ? std::vector<int>{10, 14, 19, 25} : options.resolutions;
  std::sort(resolutions.begin(), resolutions.end());
  std::vector<double> sizes = options.sizes.empty() ? std::vector<double>{9, 6.5, 4.8, 3.6} : options.sizes;
  std::sort(sizes.rbegin(), sizes.rend());
  const std::string out = options.out.empty() ? sourcePath("docs/studies/families.md") : options.out;
  const bool graded = options.gmshGrade > 1;
  const fs::path meshDir = fs::path(SUTURA_BINARY_DIR) / "study-meshes";
  fs::create_directories(meshDir);

  std::string md =
      "# Two mesh families\n\nProduced by\n\n```\n" + command +
      "\n```\n\n(`tools/study/FamiliesStudy.cpp`). Each scene is solved on the generated mesh "
      "(`<BreastGeometry>`, structured, `resolution` below; a scene's own `angularLayers` is scaled with it, "
      "or set by --layers-per-resolution) and "
      "on Gmsh meshes of the same geometry (`tools/study/geometries/<scene>.geo`, unstructured, maximum size h, "
      "minimum h/2" +
      (graded
           ? "; graded: the size falls linearly to h/" + fmt("%.3g", options.gmshGrade) +
                 " within 20 mm of the singular lines (fold, released sectors' edges, suture lines, axis, apex)"
           : std::string()) +
      "), both stages. *u* = displacement of the stage (solved minus the stage's rest); the field "
      "differences compare u of the two meshes in the incised rest configuration: one mesh's nodal u against "
      "the other's u interpolated there (linear in each tetrahedron; a node outside the other mesh, on the "
      "chords of the curved skin, takes the nearest tetrahedron's clamped weights), RMS and max over the "
      "nodes, relative to the RMS of |u| at the same nodes. *sector layers*: angular element layers of the "
      "generated mesh across a released base sector (30°). Orders and Richardson values from the three finest "
      "meshes of each family (q = q∞ + C h^p, h ∝ 1/resolution or h).\n\n";
  bool allConverged = true;
  std::string verdicts;
  std::vector<PlotPanel> panels = {
      {"suture", "thousand tetrahedra", "field RMS difference, % of RMS u", {}},
      {"gravity", "thousand tetrahedra", "field RMS difference, % of RMS u", {}}};
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c"};
  int sceneIndex = 0;
  for (const std::string& scene : scenes) {
    const std::string xml = readText(scene);
    const std::string stem = fs::path(scene).stem().string();
    const std::string geo = sourcePath("tools/study/geometries/" + stem + ".geo");
    const int sceneResolution = std::atoi(geometryAttribute(xml, "resolution").c_str());
    const int sceneLayers = std::atoi(geometryAttribute(xml, "angularLayers").c_str());
    Family gen{"generated", {}}, gmsh{"Gmsh", {}};
    for (int r : resolutions) {
      Level level;
      level.label = "res " + std::to_string(r);
      level.refinement = r;
      RunRequest request{scene, options.overrides, options.solverElement, {}};
      request.overrides.insert(request.overrides.begin(), "breast.resolution=" + std::to_string(r));
      if (options.rimGrading > 1) {
        request.overrides.insert(request.overrides.begin() + 1,
                                 "breast.rimGrading=" + fmt("%.6g", options.rimGrading));
        level.label += " / rim " + fmt("%.3g", options.rimGrading);
      }
      if (options.layersPerResolution > 0) {
        const int layers =
            std::max(8, 8 * static_cast<int>(std::lround(options.layersPerResolution * r / 8)));
        request.overrides.insert(request.overrides.begin() + 1,
                                 "breast.angularLayers=" + std::to_string(layers));
        level.label += " (" + std::to_string(layers) + " layers)";
      } else if (sceneLayers > 0 && sceneResolution > 0) {
        // The scene's layer count scaled, kept a multiple of 8 (mirror symmetry, sectors on layers).
        const int layers =
            std::max(8, 8 * static_cast<int>(std::lround(sceneLayers * double(r) / sceneResolution / 8)));
        request.overrides.insert(request.overrides.begin() + 1,
                                 "breast.angularLayers=" + std::to_string(layers));
        level.label += " (" + std::to_string(layers) + " layers)";
      }
      level.run = runStudyScene(request, stem + " generated resolution " + std::to_string(r));
      if (level.run.loaded) level.sectorLayers = sectorLayers(level.run.originalMesh);
      allConverged = allConverged && level.run.converged();
      gen.levels.push_back(std::move(level));
    }
    if (!fs::exists(geo)) {
      md += "## " + scene + "\n\nNo Gmsh geometry " + geo + ".\n\n";
      continue;
    }
    for (double h : sizes) {
      Level level;
      level.label = "h " + fmt("%.3g", h) + " mm" + (graded ? " / " + fmt("%.3g", options.gmshGrade) : "");
      level.refinement = 1 / h;
      const std::string meshStem =
          stem + "_h" + fmt("%.3g", h) + (graded ? "_grade" + fmt("%.3g", options.gmshGrade) : "");
      const std::string msh = (meshDir / (meshStem + ".msh")).string();
      try {
        meshWithGmsh(geo, h * 1e-3, options.gmshGrade, msh);
        const std::string sceneFile = (meshDir / (meshStem + ".xml")).string();
        writeFile(sceneFile, gmshScene(xml, msh));
        RunRequest request{sceneFile, options.overrides, options.solverElement, {}};
        level.run = runStudyScene(request, stem + " Gmsh h " + fmt("%.3g", h) + " mm");
      } catch (const std::exception& e) {
        level.run.error = e.what();
        std::fprintf(stderr, "sutura-study: %s\n", e.what());
      }
      allConverged = allConverged && level.run.converged();
      gmsh.levels.push_back(std::move(level));
    }
    md += "## " + scene + "\n\n";
    for (int k = 0; k < 2; ++k)
      addPlotSeries(panels[k], stem, colours[sceneIndex % 3], gen, gmsh, k == 0 ? "suture" : "gravity");
    ++sceneIndex;
    for (const std::string stage : {"suture", "gravity"}) {
      md += "### Stage " + stage + "\n\nGenerated family:\n\n" + levelsTable(gen, stage) +
            "\nGmsh family:\n\n" + levelsTable(gmsh, stage) +
            "\nSuccessive refinements, generated (the finer field interpolated at the "
            "coarser nodes):\n\n" +
            successiveTable(gen, stage) + "\nSuccessive refinements, Gmsh:\n\n" +
            successiveTable(gmsh, stage) +
            "\nGenerated against Gmsh, pair by pair (field at the Gmsh nodes, "
            "the generated field interpolated; then the RMS the other way round):\n\n" +
            crossTable(gen, gmsh, stage) + "\nObserved orders and Richardson values:\n\n" +
            ordersTable(gen, gmsh, stage) +
            "\nThe whole field extrapolated per family (three finest levels, node by node at the finest "
            "Gmsh nodes):\n\n" +
            extrapolatedTable(gen, gmsh, stage) + "\nWhere the finest pair differs (at the Gmsh nodes):\n\n" +
            whereTable(gen, gmsh, stage) + "\n";
      if (!gen.levels.empty() && !gmsh.levels.empty()) {
        const auto d = fieldDifference(gmsh.levels.back().run, gen.levels.back().run, stage);
        const StageNumbers *sa = gen.levels.back().run.stage(stage),
                           *sb = gmsh.levels.back().run.stage(stage);
        if (d && sa && sb) {
          const double rel = d->rmsMagnitude > 0 ? 100 * d->rmsDifference / d->rmsMagnitude : NAN;
          const double apex = mm((sb->apex - sa->apex).norm());
          verdicts += "- " + stem + ", " + stage + ", finest pair " + gen.levels.back().label + " / " +
                      gmsh.levels.back().label + ": field RMS difference " + fmt("%.2f %%", rel) +
                      " of RMS u (target ≤ 1 %: " + (rel <= 1 ? "met" : "**not met**") + "), apex " +
                      fmt("%.3f mm", apex) +
                      " apart (target ≤ 0.3 mm: " + (apex <= 0.3 ? "met" : "**not met**") + ").\n";
        }
      }
    }
  }
  const std::string plot = fs::path(out).replace_extension(".svg").string();
  writeFile(plot, svgLinePlot("Generated against Gmsh (solid) and successive refinements (dashed: generated "
                              "dark, Gmsh light)",
                              panels));
  md += "Plot: `" + fs::path(plot).filename().string() + "`.\n\n";
  return finishReport(std::move(md), verdicts, allConverged, out);
}

}  // namespace sutura::study
