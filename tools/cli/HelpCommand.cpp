#include "tools/cli/HelpCommand.h"

#include <iostream>

#include "framework/core/Factory.h"
#include "tools/cli/CommandLine.h"
#include "tools/cli/ExitCodes.h"

namespace sutura::cli {
namespace {

// The scene elements that are not components (`sutura components` mentions them).
const char* builtinElementHelp(const std::string& name) {
  if (name == "Node")
    return "Node: a group of components, and a stage when it holds a MechanicalState and a solver\n\n"
           "fields:\n"
           "  name  (text, required)\n"
           "      The node's name: unique among the nodes and components of its parent; paths use it\n"
           "      (@/suture/state, --set suture/tissue.youngModulus=...)\n\n"
           "A node's children are components and nodes, in document order; run() runs them in that order.\n";
  if (name == "Include")
    return "Include: puts the content of another scene's <Scene> where it stands\n\n"
           "fields:\n"
           "  file  (file path, required)\n"
           "      The scene file to include, relative to the including file; include cycles are errors\n";
  if (name == "Scene")
    return "Scene: the root element of a scene file: the root node (path \"/\"); it has no fields\n";
  return nullptr;
}

}  // namespace

int runHelpCommand(const std::vector<std::string>& args) {
  AllowedOptions allowed;
  allowed.sets = false;
  allowed.plugins = true;
  SceneArguments a = parseSceneArguments(args, allowed, "help");
  if (a.scene.empty())
    throw UsageError("help: which component? sutura help COMPONENT (sutura components lists them)");
  loadPlugins(a.plugins);
  if (const char* text = builtinElementHelp(a.scene)) {
    std::cout << text;
    return kSuccess;
  }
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
