// Mesh convergence: each scene at several resolutions, every metric compared with the
// finest mesh, and the displacement fields compared node by node (the fine field
// interpolated at the coarse nodes).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <utility>

#include "tools/study/ConvergenceOrder.h"
#include "tools/study/FieldComparison.h"
#include "tools/study/Studies.h"
#include "tools/study/StudyRun.h"
#include "tools/study/StudyTables.h"

namespace sutura::study {
namespace {

std::string readText(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A BreastGeometry attribute given in the scene file, or -1.
int sceneAttribute(const std::string& xml, const std::string& name) {
  const std::regex geometry(R"(<BreastGeometry\b[^>]*>)");
  std::smatch element;
  if (!std::regex_search(xml, element, geometry)) return -1;
  const std::string e = element.str();
  const std::regex attribute("\\b" + name + "=\"([0-9]+)\"");
  std::smatch m;
  if (!std::regex_search(e, m, attribute)) return -1;
  return std::stoi(m[1].str());
}

double mm(double m) { return 1e3 * m; }

double sutureLength(const StageNumbers& s) { return s.sutureLeft ? s.sutureLeft->length : NAN; }
double sutureDeviation(const StageNumbers& s) {
  double d = NAN;
  if (s.sutureLeft) d = s.sutureLeft->maxDeviation;
  if (s.sutureRight)
    d = std::isnan(d) ? s.sutureRight->maxDeviation : std::max(d, s.sutureRight->maxDeviation);
  return d;
}

struct Level {
  int resolution = 0;
  int angularLayers = -1;
  RunResult run;
};

// |a - b| / |b| in %: for the apex position A, measured from the axis foot O = (0, 0, 0).
double relativeDistance(const Vec3& a, const Vec3& b) {
  return b.norm() > 0 ? 100 * (a - b).norm() / b.norm() : NAN;
}

double apexDisplacement(const StageNumbers& s) { return (s.apex - s.apexRest).norm(); }
double apexBallDisplacement(const StageNumbers& s) {
  return s.apexBallDisplacement ? s.apexBallDisplacement->norm() : NAN;
}

// Each resolution against the previous one (not the finest): what a user refining a mesh
// step by step sees, and where the paper's "< 1 %" would be met.
std::string successiveChanges(const std::vector<Level>& levels, const std::string& stage) {
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 1; i < levels.size(); ++i) {
    const StageNumbers* a = levels[i - 1].run.stage(stage);
    const StageNumbers* b = levels[i].run.stage(stage);
    if (!a || !b) continue;
    const Vec3 ua = a->apex - a->apexRest, ub = b->apex - b->apexRest;
    rows.push_back({std::to_string(levels[i - 1].resolution) + " → " + std::to_string(levels[i].resolution),
                    fmt("%.3f", mm((b->apex - a->apex).norm())),
                    fmt("%.2f %%", relativeDistance(b->apex, a->apex)),
                    fmt("%.2f %%", ub.norm() > 0 ? 100 * (ub - ua).norm() / ub.norm() : NAN),
                    a->apexBallDisplacement && b->apexBallDisplacement && b->apexBallDisplacement->norm() > 0
                        ? fmt("%.2f %%", 100 * (*b->apexBallDisplacement - *a->apexBallDisplacement).norm() /
                                             b->apexBallDisplacement->norm())
                        : "n/a",
                    percent(b->energy, a->energy), fmt("%.3f", b->minDetF)});
  }
  if (rows.empty()) return "";
  return "Change from the previous resolution (apex A: % of |A|, A measured from the axis foot O; apex u: % of "
         "the finer |u|; energy: % of the coarser):\n\n" +
         markdownTable({"resolutions", "apex moves mm", "apex A", "apex u", "apex ball u", "energy",
                        "min det F (finer)"},
                       rows) +
         "\n";
}

// The observed order p and the Richardson value q∞ from the three finest meshes
// (q = q∞ + C h^p, h ∝ 1/resolution), and how far the finest mesh is from q∞.
std::string observedOrders(const std::vector<Level>& levels, const std::string& stage) {
  if (levels.size() < 3) return "";
  const Level &l1 = levels[levels.size() - 3], &l2 = levels[levels.size() - 2], &l3 = levels.back();
  const StageNumbers *s1 = l1.run.stage(stage), *s2 = l2.run.stage(stage), *s3 = l3.run.stage(stage);
  if (!s1 || !s2 || !s3) return "";
  struct Quantity {
    const char* name;
    double scale;  // to the printed unit
    const char* pattern;
    double (*of)(const StageNumbers&);
  };
  const Quantity quantities[] = {
      {"apex abs(u) mm", 1e3, "%.3f", [](const StageNumbers& s) { return apexDisplacement(s); }},
      {"apex ball abs(u) mm", 1e3, "%.3f", [](const StageNumbers& s) { return apexBallDisplacement(s); }},
      {"apex u_y mm", 1e3, "%.3f", [](const StageNumbers& s) { return s.apex.y() - s.apexRest.y(); }},
      {"apex u_z mm", 1e3, "%.3f", [](const StageNumbers& s) { return s.apex.z() - s.apexRest.z(); }},
      {"projection mm", 1e3, "%.3f", [](const StageNumbers& s) { return s.projection; }},
      {"suture L mm", 1e3, "%.3f", [](const StageNumbers& s) { return sutureLength(s); }},
      {"volume mL", 1e6, "%.2f", [](const StageNumbers& s) { return s.volumeAfter; }},
      {"energy J", 1, "%.5f", [](const StageNumbers& s) { return s.energy; }},
  };
  std::vector<std::vector<std::string>> rows;
  for (const Quantity& q : quantities) {
    const double q1 = q.scale * q.of(*s1), q2 = q.scale * q.of(*s2), q3 = q.scale * q.of(*s3);
    const ObservedOrder o = observedOrder(l1.resolution, q1, l2.resolution, q2, l3.resolution, q3);
    rows.push_back({q.name, fmt(q.pattern, q1), fmt(q.pattern, q2), fmt(q.pattern, q3),
                    o.valid ? fmt("%.2f", o.order) : o.reason,
                    o.valid ? fmt(q.pattern, o.extrapolated) : "n/a",
                    o.valid ? percent(q3, o.extrapolated) : "n/a"});
  }
  const std::string r1 = std::to_string(l1.resolution), r2 = std::to_string(l2.resolution),
                    r3 = std::to_string(l3.resolution);
  return "Observed order p and Richardson extrapolation q∞ from the three finest meshes (q = q∞ + C h^p, "
         "h ∝ 1/resolution; \"slower than log\": the values change at least like ln(resolution), no limit "
         "in sight; \"not monotone\": no order can be read):\n\n" +
         markdownTable({"quantity", r1, r2, r3, "order p", "q∞", r3 + " vs q∞"}, rows) + "\n";
}

// The verdict's second line: the first step whose apex position / displacement change
// (from the previous resolution) is under 1 %.
std::string firstSmallChanges(const std::vector<Level>& levels, const std::string& stage,
                              const std::string& scene) {
  auto first = [&](bool position) -> std::string {
    for (size_t i = 1; i < levels.size(); ++i) {
      const StageNumbers* a = levels[i - 1].run.stage(stage);
      const StageNumbers* b = levels[i].run.stage(stage);
      if (!a || !b) continue;
      const double change = position ? relativeDistance(b->apex, a->apex)
                                     : 100 * ((b->apex - b->apexRest) - (a->apex - a->apexRest)).norm() /
                                           std::max(apexDisplacement(*b), 1e-300);
      if (change < 1)
        return std::to_string(levels[i - 1].resolution) + " → " + std::to_string(levels[i].resolution) +
               " (" + fmt("%.2f %%", change) + ")";
    }
    return "never";
  };
  return "  - " + scene + ", " + stage + ": first step under 1 %: apex position " + first(true) +
         ", apex displacement " + first(false) + ".\n";
}

}  // namespace

int runConvergenceStudy(const StudyOptions& options, const std::string& command) {
  std::vector<std::string> scenes = options.scenes;
  if (scenes.empty())
    scenes = {sourcePath("scenes/reduction_symmetric.xml"), sourcePath("scenes/reduction_asymmetric.xml"),
              sourcePath("scenes/reduction_front_rear.xml")};
  std::vector<int> resolutions =
      options.resolutions.empty() ? std::vector<int>{4, 6, 8, 10} : options.resolutions;
  std::sort(resolutions.begin(), resolutions.end());
  const std::string out = options.out.empty() ? defaultReport("convergence") : options.out;

  std::string md =
      "# Mesh convergence\n\nProduced by\n\n```\n" + command +
      "\n```\n\n(`tools/study/ConvergenceStudy.cpp`). Each scene is run at the resolutions " +
      "below (BreastGeometry `resolution`; when the scene fixes `angularLayers`, it is scaled in " +
      "proportion), both stages, and every figure is compared with the finest mesh. Apex = nipple A; " +
      "*u* = displacement of the stage (solved minus the stage's rest), *A* = its position (from the axis foot " +
      "O on the trunk, so |A| ≈ 73 mm while |u| is a few mm: the same move is a much smaller % of A); *apex ball u* = " +
      "the volume-weighted mean displacement of the tetrahedra within 20 mm of A (a regional figure that " +
      "converges where the point value at A need not, docs/studies/corner.md); suture line = γL " +
      "(length) and the larger deviation from straight of γL and γR. The field columns compare the " +
      "whole displacement field of the stage: the finest mesh's field, interpolated at each coarser " +
      "mesh's nodes, minus the coarse field; max and RMS over the nodes, in % of the finest field's " +
      "largest displacement.\n\n";
  if (!options.solverElement.empty())
    md += "Solver element of every stage replaced by `" + options.solverElement + "`.\n\n";
  if (!options.overrides.empty()) {
    md += "Overrides:";
    for (const auto& o : options.overrides) md += " `" + o + "`";
    md += "\n\n";
  }

  bool allConverged = true;
  std::string verdicts;
  for (const std::string& scene : scenes) {
    const std::string xml = readText(scene);
    const int sceneResolution = sceneAttribute(xml, "resolution");
    const int sceneLayers = sceneAttribute(xml, "angularLayers");
    std::vector<Level> levels;
    for (int r : resolutions) {
      Level level;
      level.resolution = r;
      RunRequest request{scene, options.overrides, options.solverElement, {}};
      request.overrides.insert(request.overrides.begin(), "breast.resolution=" + std::to_string(r));
      if (sceneLayers > 0 && sceneResolution > 0) {
        level.angularLayers =
            std::max(3, static_cast<int>(std::lround(double(sceneLayers) * r / sceneResolution)));
        request.overrides.insert(request.overrides.begin() + 1,
                                 "breast.angularLayers=" + std::to_string(level.angularLayers));
      }
      level.run = runStudyScene(
          request, std::filesystem::path(scene).stem().string() + " resolution " + std::to_string(r));
      allConverged = allConverged && level.run.converged();
      levels.push_back(std::move(level));
    }
    md += "## " + scene + "\n\n";
    const Level& finest = levels.back();
    if (!finest.run.loaded) {
      md += "The finest run failed: " + finest.run.error + "\n\n";
      continue;
    }
    for (const StageNumbers& fineStage : finest.run.stages) {
      const std::string stage = fineStage.name;
      md += "### Stage " + stage + "\n\n";
      std::vector<std::vector<std::string>> values, diffs;
      double worstAtSecondFinest = 0;
      std::string worstName;
      for (const Level& level : levels) {
        const StageNumbers* s = level.run.stage(stage);
        std::string res =
            std::to_string(level.resolution) +
            (level.angularLayers > 0 ? " (" + std::to_string(level.angularLayers) + " layers)" : "");
        if (!s) {
          values.push_back({res, "failed: " + level.run.error});
          continue;
        }
        const Vec3 u = s->apex - s->apexRest;
        values.push_back(
            {res, std::to_string(s->tets), s->converged ? "yes" : "**NO**", std::to_string(s->iterations),
             fmt("%.2f", s->seconds),
             fmt("%.2f", mm(u.x())) + ", " + fmt("%.2f", mm(u.y())) + ", " + fmt("%.2f", mm(u.z())),
             fmt("%.2f", mm(u.norm())), fmt("%.2f", mm(apexBallDisplacement(*s))),
             fmt("%.2f", mm(s->projection)), fmt("%.2f", mm(sutureLength(*s))),
             fmt("%.2f", mm(sutureDeviation(*s))), fmt("%.1f", s->volumeAfter * 1e6), fmt("%.3f", s->minDetF),
             fmt("%.4e", s->energy)});
        if (&level == &finest) continue;
        const Vec3 uf = fineStage.apex - fineStage.apexRest;
        const double apexDiff = uf.norm() > 0 ? 100 * (u - uf).norm() / uf.norm() : NAN;
        const double apexPositionDiff = relativeDistance(s->apex, fineStage.apex);
        const Vector coarseU = s->positions - s->restPositions,
                     fineU = fineStage.positions - fineStage.restPositions;
        const FieldDifference f =
            compareFields(level.run.originalMesh, coarseU, finest.run.originalMesh, fineU);
        const double fieldMax = f.maxFineMagnitude > 0 ? 100 * f.maxDifference / f.maxFineMagnitude : NAN;
        const double fieldRms = f.maxFineMagnitude > 0 ? 100 * f.rmsDifference / f.maxFineMagnitude : NAN;
        diffs.push_back({res, s->converged ? "yes" : "**NO**", fmt("%.2f %%", apexDiff),
                         fmt("%.2f %%", apexPositionDiff), percent(s->projection, fineStage.projection),
                         percent(sutureLength(*s), sutureLength(fineStage)),
                         percent(sutureDeviation(*s), sutureDeviation(fineStage)),
                         percent(s->volumeAfter, fineStage.volumeAfter), percent(s->energy, fineStage.energy),
                         fmt("%.2f %%", fieldMax), fmt("%.2f %%", fieldRms)});
        if (&level == &levels[levels.size() - 2]) {
          auto consider = [&](double v, const char* name) {
            if (std::isfinite(v) && std::abs(v) > worstAtSecondFinest) {
              worstAtSecondFinest = std::abs(v);
              worstName = name;
            }
          };
          auto rel = [](double a, double b) { return b != 0 ? 100 * (a - b) / std::abs(b) : NAN; };
          consider(apexDiff, "apex displacement");
          consider(apexPositionDiff, "apex position");
          consider(rel(s->projection, fineStage.projection), "projection");
          consider(rel(sutureLength(*s), sutureLength(fineStage)), "suture-line length");
          consider(rel(sutureDeviation(*s), sutureDeviation(fineStage)), "suture-line deviation");
          consider(rel(s->volumeAfter, fineStage.volumeAfter), "volume");
          consider(rel(s->energy, fineStage.energy), "energy");
          consider(fieldMax, "displacement field (max)");
        }
      }
      md += markdownTable({"resolution", "tets", "converged", "iter", "time s", "apex u (x, y, z) mm",
                           "apex abs(u) mm", "apex ball abs(u) mm", "projection mm", "suture L mm",
                           "suture dev mm", "volume mL", "min det F", "energy J"},
                          values);
      md += "\nDifference to the finest mesh (resolution " + std::to_string(finest.resolution) + "):\n\n";
      md += markdownTable({"resolution", "converged", "apex u", "apex A", "projection", "suture L",
                           "suture dev", "volume", "energy", "field max", "field RMS"},
                          diffs);
      md += "\n" + successiveChanges(levels, stage) + observedOrders(levels, stage);
      if (levels.size() >= 2) {
        const std::string line = "- " + scene + ", " + stage + ": between resolution " +
                                 std::to_string(levels[levels.size() - 2].resolution) + " and " +
                                 std::to_string(finest.resolution) + " the largest change is " +
                                 fmt("%.2f %%", worstAtSecondFinest) + " (" + worstName + ") — " +
                                 (worstAtSecondFinest < 1 ? "under" : "**not** under") +
                                 " the paper's 1 %.\n";
        verdicts += line + firstSmallChanges(levels, stage, scene);
      }
    }
  }
  return finishReport(std::move(md), verdicts, allConverged, out);
}

}  // namespace sutura::study
