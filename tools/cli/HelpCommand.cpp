#include "tools/cli/HelpCommand.h"

#include <iostream>

#include "framework/core/Factory.h"
#include "tools/cli/CommandLine.h"
#include "tools/cli/ExitCodes.h"

namespace sutura::cli {

int runHelpCommand(const std::vector<std::string>& args) {
  AllowedOptions allowed;
  allowed.sets = false;
  allowed.plugins = true;
  SceneArguments a = parseSceneArguments(args, allowed, "help");
  if (a.scene.empty())
    throw UsageError("help: which component? sutura help COMPONENT (sutura components lists them)");
  loadPlugins(a.plugins);
  const ComponentInfo* info = Factory::instance().find(a.scene);
  if (!info) {
    std::vector<std::string> names;
    for (const ComponentInfo* c : Factory::instance().all()) names.push_back(c->name);
    throw UsageError("help: unknown component '" + a.scene + "'" + didYouMean(a.scene, names) +
                     "; sutura components lists them");
  }
  std::cout << info->name << ": " << info->description << "\n";
  std::cout << "category " << info->category << ", library " << info->library << "\n\nfields:\n";
  for (const FieldDoc& f : Factory::fieldDocs(*info)) {
    std::cout << "  " << f.name << "  (" << f.type;
    if (!f.unit.empty()) std::cout << ", " << f.unit;
    if (f.required)
      std::cout << ", required";
    else if (!f.defaultText.empty())
      std::cout << ", default " << f.defaultText;
    else
      std::cout << ", optional";
    if (!f.constraint.empty()) std::cout << ", " << f.constraint;
    std::cout << ")\n      " << f.help << '\n';
  }
  std::cout
      << "\nA value \"@component.field\" reads another component's field; links name components as \"@name\" or \"@/node/name\".\n";
  return kSuccess;
}

}  // namespace sutura::cli
