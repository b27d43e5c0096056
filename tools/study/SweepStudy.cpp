// Error analysis (the paper's purpose): how the nipple (apex) position, the projection and
// the suture line change with the incision's asymmetry. Two sweeps of the symmetric scene:
// alphaR at fixed alphaL = 30 deg with theta = the signed mean (alphaR - alphaL) / 2, and
// theta at alphaL = alphaR = 30 deg.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "tools/study/Studies.h"
#include "tools/study/StudyRun.h"
#include "tools/study/StudyTables.h"
#include "tools/study/SvgLinePlot.h"

namespace sutura::study {
namespace {

struct SweepPoint {
  double parameter = 0;  // the swept value, deg
  double alphaL = 0, alphaR = 0, theta = 0;
  RunResult run;
};

std::string deg(double v) { return fmt("%g", v); }

constexpr int kSweepAngularLayers = 16;

std::vector<SweepPoint> runSweep(const StudyOptions& options, const std::string& scene,
                                 const std::string& name, const std::vector<double>& values,
                                 double alphaLFixed, bool sweepAlphaR) {
  std::vector<SweepPoint> points;
  for (double v : values) {
    SweepPoint p;
    p.parameter = v;
    p.alphaL = alphaLFixed;
    p.alphaR = sweepAlphaR ? v : 30.0;
    p.theta = sweepAlphaR ? (p.alphaR - p.alphaL) / 2 : v;
    RunRequest request{scene, options.overrides, options.solverElement, {}};
    // One angular layer count for the whole sweep (the default mesh's 16): the automatic
    // count follows the kept angle and would jump (16 -> 14 between alphaR = 35 and 40 deg),
    // a kink of the mesh, not of the surgery. A user's own breast.angularLayers comes later
    // and wins.
    request.overrides.insert(
        request.overrides.begin(),
        {"breast.angularLayers=" + std::to_string(kSweepAngularLayers), "breast.alphaL=" + deg(p.alphaL),
         "breast.alphaR=" + deg(p.alphaR), "suture/suturePlane.angle=" + deg(p.theta)});
    p.run = runStudyScene(
        request, name + " alphaL " + deg(p.alphaL) + " alphaR " + deg(p.alphaR) + " theta " + deg(p.theta));
    points.push_back(std::move(p));
  }
  return points;
}

double mm(double m) { return 1e3 * m; }

std::string table(const std::vector<SweepPoint>& points, const std::string& stage) {
  std::vector<std::vector<std::string>> rows;
  for (const SweepPoint& p : points) {
    const StageNumbers* s = p.run.stage(stage);
    std::vector<std::string> row{deg(p.alphaL), deg(p.alphaR), deg(p.theta)};
    if (!s) {
      row.push_back("failed: " + p.run.error);
      rows.push_back(row);
      continue;
    }
    const double dev = std::max(s->sutureLeft ? s->sutureLeft->maxDeviation : 0.0,
                                s->sutureRight ? s->sutureRight->maxDeviation : 0.0);
    row.insert(row.end(), {s->converged ? "yes" : "**NO**", fmt("%.2f", mm(s->apex.x())),
                           fmt("%.2f", mm(s->apex.y())), fmt("%.2f", mm(s->apex.z())),
                           fmt("%.2f", mm((s->apex - s->apexRest).norm())), fmt("%.2f", mm(s->projection)),
                           s->sutureLeft ? fmt("%.2f", mm(s->sutureLeft->length)) : "n/a",
                           s->sutureRight ? fmt("%.2f", mm(s->sutureRight->length)) : "n/a",
                           fmt("%.2f", mm(dev)), fmt("%.1f", s->volumeAfter * 1e6), fmt("%.3f", s->minDetF)});
    rows.push_back(row);
  }
  return markdownTable(
      {"αL", "αR", "θ", "converged", "apex x mm", "apex y mm", "apex z mm", "apex moved mm", "projection mm",
       "γL length mm", "γR length mm", "max dev. from straight mm", "volume mL", "min det F"},
      rows);
}

std::vector<std::string> stageNames(const std::vector<SweepPoint>& points) {
  for (const SweepPoint& p : points)
    if (p.run.loaded && !p.run.stages.empty()) {
      std::vector<std::string> names;
      for (const auto& s : p.run.stages) names.push_back(s.name);
      return names;
    }
  return {};
}

std::string plot(const std::vector<SweepPoint>& points, const std::string& title, const std::string& xLabel) {
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  PlotPanel lateral{"Apex lateral position x", xLabel, "apex x [mm] (+x: the αL side)", {}};
  PlotPanel height{"Apex height z", xLabel, "apex z [mm] (rest: 0)", {}};
  const std::vector<std::string> stages = stageNames(points);
  for (size_t k = 0; k < stages.size(); ++k) {
    PlotSeries x{"after " + stages[k], colours[k % 4], k > 0, {}, {}}, z = x;
    for (const SweepPoint& p : points) {
      const StageNumbers* s = p.run.stage(stages[k]);
      x.x.push_back(p.parameter);
      z.x.push_back(p.parameter);
      x.y.push_back(s ? mm(s->apex.x()) : NAN);
      z.y.push_back(s ? mm(s->apex.z()) : NAN);
    }
    lateral.series.push_back(x);
    height.series.push_back(z);
  }
  return svgLinePlot(title, {lateral, height});
}

}  // namespace

int runSweepStudy(const StudyOptions& options, const std::string& command) {
  const std::string scene =
      options.scenes.empty() ? sourcePath("scenes/reduction_symmetric.xml") : options.scenes.front();
  const std::string out = options.out.empty() ? defaultReport("sweep") : options.out;
  const std::filesystem::path folder = std::filesystem::path(out).parent_path();

  const std::vector<SweepPoint> alphaR =
      runSweep(options, scene, "sweep", {20, 25, 30, 35, 40, 45}, 30, true);
  const std::vector<SweepPoint> theta = runSweep(options, scene, "sweep", {-10, -5, 0, 5, 10}, 30, false);

  bool allConverged = true;
  for (const auto* sweep : {&alphaR, &theta})
    for (const auto& p : *sweep) allConverged = allConverged && p.run.converged();

  writeFile((folder / "sweep_alphaR.svg").string(),
            plot(alphaR, "Apex vs right wedge angle αR (αL = 30°, θ = (αR − αL)/2)", "αR [deg]"));
  writeFile((folder / "sweep_theta.svg").string(),
            plot(theta, "Apex vs suture plane angle θ (αL = αR = 30°)", "θ [deg]"));

  std::string md =
      "# Error analysis: incision asymmetry and suture plane angle\n\nProduced by\n\n```\n" + command +
      "\n```\n\n(`tools/study/SweepStudy.cpp`) on `" + scene +
      "`, overriding `breast.alphaL`, `breast.alphaR` and `suture/suturePlane.angle` (θ; the "
      "closing guess follows it), with `breast.angularLayers=" +
      std::to_string(kSweepAngularLayers) +
      "` for every run (the automatic count follows the kept angle and would put a mesh kink in the "
      "curves). Apex = nipple A (rest position on the axis, x = z = 0); x lateral "
      "(+x = the side of the left cut face at φ = −αL and of γL), y anterior, z up. The suture-line deviation is the larger "
      "of γL's and γR's largest distance from their chord.\n\n";
  for (const auto& [name, points, svg] :
       {std::tuple<std::string, const std::vector<SweepPoint>*, std::string>{
            "αR sweep at αL = 30°, θ = (αR − αL)/2", &alphaR, "sweep_alphaR.svg"},
        {"θ sweep at αL = αR = 30°", &theta, "sweep_theta.svg"}}) {
    md += "## " + name + "\n\n![" + name + "](" + svg + ")\n\n";
    for (const std::string& stage : stageNames(*points))
      md += "### Stage " + stage + "\n\n" + table(*points, stage) + "\n";
  }
  if (!allConverged)
    md += "Some runs did **not** converge (marked **NO**): their numbers are the last iterate.\n\n";
  writeFile(out, md);
  std::fprintf(stderr, "sutura-study: wrote %s, sweep_alphaR.svg, sweep_theta.svg\n", out.c_str());
  return allConverged ? 0 : 1;
}

}  // namespace sutura::study
