#pragma once
// Parsing of the arguments shared by the scene commands (run, check):
//   SCENE [--set node/component.field=value]... [--out DIR] [--coarse LEVEL]... [--plugin NAME]...
//   and, for every command that takes them, the trust options:
//   [--plugin-dir DIR]... [--no-plugins] [--max-input-mib N]
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sutura {
class Scene;
}

namespace sutura::cli {

// The command line is wrong: exit code 2 with the message and a pointer to --help.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SceneArguments {
  std::string scene;                              // "" when none was given
  std::vector<std::string> sets;                  // --set texts, in order (later ones win)
  std::optional<std::string> out;                 // --out DIR
  std::vector<std::string> coarse;                // --coarse LEVEL texts, coarsest first (run)
  std::vector<std::string> plugins;               // --plugin NAME (components and help)
  std::vector<std::string> pluginDirs;            // --plugin-dir DIR (absolute)
  bool noPlugins = false;                         // --no-plugins
  std::optional<unsigned long long> maxInputMib;  // --max-input-mib N
};

struct AllowedOptions {
  bool scene = true, sets = true, out = false, plugins = false, coarse = false;
};

// Throws UsageError for an unknown option, a missing option value or a second scene.
// Applies the trust options (PluginLoader.h, InputFile.h) for the rest of the process.
SceneArguments parseSceneArguments(const std::vector<std::string>& args, const AllowedOptions& allowed,
                                   const std::string& command);

// Prints the messages the scene has collected so far, then echoes new ones as they come
// (information to stdout, warnings and errors to stderr).
void echoSceneMessages(Scene& scene);

// Loads every --plugin library (so that `components` and `help` can show its components).
void loadPlugins(const std::vector<std::string>& plugins);

}  // namespace sutura::cli
