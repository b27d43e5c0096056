#include "tools/cli/RunCommand.h"

#include <unistd.h>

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
                    const std::vector<std::string>& sets, const std::vector<CoarseLevel>& coarse,
                    const std::string& coarseFrom, Scene& scene, const RunContext& context) {
  JsonObject record;
  record.set("program", std::string("sutura ") + SUTURA_VERSION);
  record.set("scene", std::filesystem::absolute(scenePath).lexically_normal().string());
  JsonArray overrides;
  for (const auto& s : sets) overrides.emplace_back(s);
  record.set("overrides", std::move(overrides));
  JsonArray levels;
  for (const CoarseLevel& c : coarse) levels.emplace_back(c.text);
  record.set("coarseLevels", std::move(levels));
  record.set("coarseLevelsFrom", coarseFrom);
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
  const auto say = [](const std::string& line) { std::cout << "sutura: " << line << '\n'; };
  std::vector<CoarseLevel> levels;
  std::string coarseFrom = "--coarse";
  if (a.coarse.empty()) {
    DefaultCoarseLevels automatic = defaultCoarseLevels(*scene);
    if (!automatic.note.empty()) say(automatic.note);
    levels = std::move(automatic.levels);
    coarseFrom = "default";
  } else if (a.coarse != std::vector<std::string>{"none"}) {
    for (const auto& text : a.coarse) {
      if ((text == "auto" || text == "none") && a.coarse.size() > 1)
        throw UsageError("run: --coarse " + text + " stands alone");
      levels.push_back(coarseLevelFor(text, *scene));
    }
  }
  if (!levels.empty()) {
    CoarseLevelHooks hooks;
    hooks.say = say;
    hooks.loaded = [](Scene& level) { echoSceneMessages(level); };
    hooks.stderrIsTerminal = ::isatty(STDERR_FILENO) != 0;
    solveCoarseLevels(scenePath, options, levels, *scene, hooks);
  }
  RunContext context(folder.temporary(), scene->messages(), ::isatty(STDERR_FILENO) != 0);
  scene->run(context);
  writeRunIndex(*scene, context, a.sets);  // results.pvd, report.html
  writeRunRecord(folder.temporary() / kRunRecordFile, scenePath, a.sets, levels, coarseFrom, *scene, context);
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
