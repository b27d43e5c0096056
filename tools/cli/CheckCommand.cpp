#include "tools/cli/CheckCommand.h"

#include <iostream>

#include "framework/core/SceneLoader.h"
#include "framework/stage/CoarseLevel.h"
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
  // What `sutura run` would do first, without --coarse (nothing said for a small scene).
  if (const DefaultCoarseLevels automatic = defaultCoarseLevels(*scene); !automatic.note.empty())
    std::cout << "run: " << automatic.note << '\n';
  return kSuccess;
}

}  // namespace sutura::cli
