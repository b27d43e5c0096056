// Speed: each paper scene at its own resolution and at about 100k tetrahedra, both stages,
// with the time of each stage split into setup (terms, constraint map, scatter plan),
// assembly and linear solves, and the mesh phase (loading the scene, generating the
// mesh: the run's wall time minus its stages). One run each: a benchmark report, not a
// test; figures from a shared machine vary by tens of percent.
#include <filesystem>

#include "tools/study/Studies.h"
#include "tools/study/StudyRun.h"
#include "tools/study/StudyTables.h"

namespace sutura::study {

int runSpeedStudy(const StudyOptions& options, const std::string& command) {
  std::vector<std::string> scenes = options.scenes;
  if (scenes.empty())
    scenes = {sourcePath("scenes/reduction_symmetric.xml"), sourcePath("scenes/reduction_asymmetric.xml"),
              sourcePath("scenes/reduction_front_rear.xml")};
  // 0 stands for "the scene's own resolution"; 25 gives 112,736 tetrahedra (27 gave 99,328
  // before the azimuth was refined with the resolution: 140k now).
  const std::vector<int> resolutions =
      options.resolutions.empty() ? std::vector<int>{0, 25} : options.resolutions;
  const std::string out = options.out.empty() ? defaultReport("speed") : options.out;

  std::vector<std::vector<std::string>> rows;
  bool allConverged = true;
  for (const std::string& scene : scenes) {
    for (int r : resolutions) {
      RunRequest request{scene, options.overrides, options.solverElement, options.coarse};
      if (r > 0) {
        // Automatic angular layers at other resolutions (a scene's fixed count is for its own).
        request.overrides.insert(request.overrides.begin(), "breast.resolution=" + std::to_string(r));
        request.overrides.insert(request.overrides.begin() + 1, "breast.angularLayers=0");
      }
      const std::string name = std::filesystem::path(scene).stem().string();
      const RunResult run =
          runStudyScene(request, name + (r > 0 ? " resolution " + std::to_string(r) : " as given"));
      allConverged = allConverged && run.converged();
      if (!run.loaded) {
        rows.push_back({name, r > 0 ? std::to_string(r) : "scene", "failed: " + run.error});
        continue;
      }
      double stagesSeconds = 0;
      for (const StageNumbers& s : run.stages) stagesSeconds += s.setupSeconds + s.solveSeconds;
      for (const StageNumbers& s : run.stages)
        rows.push_back({name, r > 0 ? std::to_string(r) : "scene", std::to_string(s.tets),
                        std::to_string(s.unknowns), s.name, s.converged ? "yes" : "NO",
                        std::to_string(s.iterations), std::to_string(s.factorizations),
                        fmt("%.2f", s.setupSeconds), fmt("%.2f", s.assemblySeconds),
                        fmt("%.2f", s.linearSeconds), fmt("%.2f", s.setupSeconds + s.solveSeconds), ""});
      rows.push_back(
          {name, r > 0 ? std::to_string(r) : "scene", "", "", "all", run.converged() ? "yes" : "NO", "", "",
           "", "", "", fmt("%.2f", stagesSeconds),
           fmt("%.2f", run.wallSeconds - stagesSeconds) + " + stages = " + fmt("%.2f", run.wallSeconds)});
    }
  }
  std::string md =
      "# Speed\n\nProduced by\n\n```\n" + command +
      "\n```\n\n(`tools/study/SpeedStudy.cpp`). Each scene at its own resolution (`scene`) and at the "
      "resolutions asked (automatic angular layers), both stages, one run each. Per stage: setup "
      "(terms, constraint map, scatter plan), assembly and linear solves within the solve, and the "
      "stage's total (setup + solve); per run, the mesh phase (loading, mesh generation: wall time "
      "minus the stages) and the wall time. Exporters are not run. Seconds on the machine that ran it, "
      "from one run: a shared machine varies by tens of percent." +
      (options.coarse.empty()
           ? std::string()
           : " The stages start from coarse levels (--coarse, docs/studies/speed.md, \"Grid sequencing\"); "
             "their solves are in the first figure of the last column, with the mesh phase.") +
      "\n\n";
  md += markdownTable(
      {"scene", "resolution", "tets", "unknowns", "stage", "converged", "iterations", "factorisations",
       "setup s", "assembly s", "linear s", "stage s", "mesh s + stages s = wall s"},
      rows);
  writeFile(out, md);
  std::fprintf(stderr, "sutura-study speed: %s\n", out.c_str());
  return allConverged ? 0 : 1;
}

}  // namespace sutura::study
