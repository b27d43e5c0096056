#include "tools/cli/CheckCommand.h"

#include <iostream>

#include "framework/core/SceneLoader.h"
#include "tools/cli/CommandLine.h"
#include "tools/cli/ExitCodes.h"
#include "tools/cli/SceneSummary.h"

namespace sutura::cli {

int runCheckCommand(const std::vector<std::string>& args) {
  SceneArguments a = parseSceneArguments(args, AllowedOptions{}, "check");
  if (a.scene.empty()) throw UsageError("check: which scene? sutura check SCENE");
  LoadOptions options;
  for (const auto& s : a.sets) options.overrides.push_back(parseFieldOverride(s));
  std::unique_ptr<Scene> scene = loadScene(a.scene, options);
  echoSceneMessages(*scene);
  scene->link();
  scene->init();
  printSceneSummary(*scene, std::cout);
  return kSuccess;
}

}  // namespace sutura::cli
