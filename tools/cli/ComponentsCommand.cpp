#include "tools/cli/ComponentsCommand.h"

#include <algorithm>
#include <iomanip>
#include <iostream>

#include "framework/core/Factory.h"
#include "tools/cli/CommandLine.h"
#include "tools/cli/ExitCodes.h"

namespace sutura::cli {

int runComponentsCommand(const std::vector<std::string>& args) {
  AllowedOptions allowed;
  allowed.scene = false;
  allowed.sets = false;
  allowed.plugins = true;
  SceneArguments a = parseSceneArguments(args, allowed, "components");
  loadPlugins(a.plugins);
  std::vector<const ComponentInfo*> all = Factory::instance().all();
  std::size_t width = 0;
  for (const ComponentInfo* c : all) width = std::max(width, c->name.size());
  std::string category;
  for (const ComponentInfo* c : all) {
    if (c->category != category) {
      category = c->category;
      std::cout << category << ":\n";
    }
    std::cout << "  " << std::left << std::setw(static_cast<int>(width)) << c->name << "  " << c->description;
    if (c->library != "builtin") std::cout << " [plugin " << c->library << "]";
    std::cout << '\n';
  }
  std::cout
      << "\n<Node name=\"...\"> groups components; <Include file=\"...\"/> inserts another scene's content.\n"
         "sutura help COMPONENT lists a component's fields.\n";
  return kSuccess;
}

}  // namespace sutura::cli
