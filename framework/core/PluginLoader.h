#pragma once
// Loads external component libraries ("plugins"): libNAME.so. A plugin is code: loading
// one runs it with the user's rights, so libraries load only from folders the user chose,
// never from where a scene (or a file it includes) lies:
//   1. the folders given on the command line (--plugin-dir DIR, setPluginDirs),
//   2. the absolute folders of SUTURA_PLUGIN_PATH (':'-separated; relative or empty
//      entries are ignored: they would depend on the working folder),
//   3. the lib/ folder next to the running program's bin/ (build/lib).
// Before dlopen the file is checked: its real path (symbolic links resolved) is a regular
// file, not writable by group or others, owned by the user or root. Every library loaded
// is named on stderr by its absolute path. setPluginsAllowed(false) (--no-plugins)
// refuses every plugin. The library registers its components from static registrars and
// must have one SUTURA_COMPONENT_LIBRARY("NAME") entry point.
#include <string>
#include <vector>

#include "framework/base/Error.h"

namespace sutura {

// Folders searched for libNAME.so, in order.
std::vector<std::string> pluginSearchPath();
// Command-line choices (process-wide).
void setPluginDirs(std::vector<std::string> absoluteDirs);
void setPluginsAllowed(bool allowed);
bool pluginsAllowed();
// Why the file at `path` may not be loaded ("" when it may): not a regular file,
// writable by group or others, owned by another user.
std::string pluginFileProblem(const std::string& path);
// Loads the plugin once (later calls for the same name do nothing) and returns the file
// loaded. Throws InputError naming `where` when plugins are refused, or the library is
// missing, unsafe to load, not loadable, has no entry point, or registers a component
// name that already exists.
std::string loadPlugin(const std::string& name, const SourceLocation& where);
bool isPluginLoaded(const std::string& name);

}  // namespace sutura
