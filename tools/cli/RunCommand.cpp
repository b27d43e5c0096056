#include "tools/cli/RunCommand.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "components/exporters/RunIndex.h"
#include "framework/core/OutputName.h"
#include "framework/core/SceneLoader.h"
#include "framework/io/Json.h"
#include "framework/stage/CoarseLevel.h"
#include "tools/cli/CommandLine.h"
#include "tools/cli/DefaultScene.h"
#include "tools/cli/ExitCodes.h"
#include "tools/cli/OutputFolder.h"

namespace sutura::cli {

namespace {

// run.json: what was run and whether it converged, so that a results folder explains itself.
void writeRunRecord(const std::filesystem::path& file, const std::string& scenePath,
                    const std::vector<std::string>& sets, const std::vector<std::string>& coarse,
                    Scene& scene, const RunContext& context) {
  JsonObject record;
  record.set("program", std::string("sutura ") + SUTURA_VERSION);
  record.set("scene", std::filesystem::absolute(scenePath).lexically_normal().string());
  JsonArray overrides;
  for (const auto& s : sets) overrides.emplace_back(s);
  record.set("overrides", std::move(overrides));
  JsonArray levels;
  for (const auto& c : coarse) levels.emplace_back(c);
  record.set("coarseLevels", std::move(levels));
  record.set("converged", context.converged());
  JsonArray reasons;
  for (const auto& r : context.notConvergedReasons()) reasons.emplace_back(r);
  record.set("notConverged", std::move(reasons));
  record.set("warnings", scene.messages().count(Severity::Warning));
  record.set("errors", scene.messages().count(Severity::Error));
  std::ofstream out(file);
  out << toJson(JsonValue(std::move(record))) << '\n';
  if (!out) throw InputError("cannot write " + file.string());
}

// "breast.resolution=13;breast.resolutionLeft=7": the overrides of one coarse level.
std::vector<std::string> levelOverrides(const std::string& level) {
  std::vector<std::string> overrides;
  std::size_t from = 0;
  while (from <= level.size()) {
    const std::size_t to = std::min(level.find(';', from), level.size());
    if (to > from) overrides.push_back(level.substr(from, to - from));
    from = to + 1;
  }
  if (overrides.empty()) throw UsageError("run: --coarse '" + level + "' names no PATH.FIELD=VALUE");
  return overrides;
}

// Grid sequencing: each --coarse level (coarsest first) solves the scene's stages with its
// overrides, starting from the level before; the fine scene's stages then start from the last.
void solveCoarseLevels(const std::string& scenePath, const LoadOptions& options,
                       const std::vector<std::string>& levels, Scene& fine,
                       const std::filesystem::path& unused) {
  std::unique_ptr<Scene> previous;
  std::string previousName;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    LoadOptions levelOptions = options;
    for (const auto& o : levelOverrides(levels[k])) levelOptions.overrides.push_back(parseFieldOverride(o));
    const std::string name = "coarse level " + std::to_string(k + 1) + " (" + levels[k] + ")";
    std::cout << "sutura: " << name << ": solving its stages first\n";
    std::unique_ptr<Scene> level;
    try {
      level = loadScene(scenePath, levelOptions);
      echoSceneMessages(*level);
      level->link();
      level->init();
    } catch (const InputError& e) {
      throw InputError(name + ": " + e.what());
    }
    if (previous) handOverCoarseSolutions(*previous, *level, previousName);
    previous.reset();  // its solutions are handed over: free its meshes before this level's solve
    RunContext context(unused, level->messages(), ::isatty(STDERR_FILENO) != 0);
    solveStagesOnly(*level, context);
    if (!context.converged())
      std::cerr << "sutura: warning: " << name
                << " did not converge; the next level starts from its last state\n";
    previous = std::move(level);
    previousName = name;
  }
  const int handed = handOverCoarseSolutions(*previous, fine, previousName);
  std::cout << "sutura: " << handed << " stage(s) start from " << previousName << '\n';
}

}  // namespace

int runRunCommand(const std::vector<std::string>& args) {
  AllowedOptions allowed;
  allowed.out = true;
  allowed.coarse = true;
  SceneArguments a = parseSceneArguments(args, allowed, "run");
  std::string scenePath = a.scene;
  if (scenePath.empty()) {
    scenePath = defaultScene();
    std::cout << "sutura: no scene given; running the default scene " << scenePath << '\n';
  }
  LoadOptions options;
  for (const auto& s : a.sets) options.overrides.push_back(parseFieldOverride(s));

  std::unique_ptr<Scene> scene = loadScene(scenePath, options);
  echoSceneMessages(*scene);
  scene->link();
  scene->init();

  std::filesystem::path outDir = a.out
                                     ? std::filesystem::path(*a.out)
                                     : std::filesystem::path("out") / std::filesystem::path(scenePath).stem();
  OutputFolder folder(outDir);  // removed again unless committed
  if (!a.coarse.empty())
    solveCoarseLevels(scenePath, options, a.coarse, *scene, folder.temporary() / "unused");
  RunContext context(folder.temporary(), scene->messages(), ::isatty(STDERR_FILENO) != 0);
  scene->run(context);
  writeRunIndex(*scene, context, a.sets);  // results.pvd, report.html
  writeRunRecord(folder.temporary() / kRunRecordFile, scenePath, a.sets, a.coarse, *scene, context);
  folder.commit();

  if (!context.converged()) {
    std::cerr << "sutura: not converged:";
    for (const auto& r : context.notConvergedReasons()) std::cerr << "\n  " << r;
    std::cerr << "\nthe last state was written to " << outDir.string() << " (marked as not converged in "
              << kRunRecordFile << ")\n";
    return kNotConverged;
  }
  std::cout << "results: " << outDir.string() << '\n';
  return kSuccess;
}

}  // namespace sutura::cli
