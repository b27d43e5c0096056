#pragma once
// Loads external component libraries ("plugins"): libNAME.so, searched in the folders of
// SUTURA_PLUGIN_PATH (':'-separated), then the scene's folder, then the lib/ folder next to
// the running program's bin/ (build/lib). The library registers its components from static
// registrars and must have one SUTURA_COMPONENT_LIBRARY("NAME") entry point.
#include <string>
#include <vector>

#include "framework/base/Error.h"

namespace sutura {

// Folders searched for libNAME.so, in order.
std::vector<std::string> pluginSearchPath(const std::string& sceneDir);
// Loads the plugin once (later calls for the same name do nothing) and returns the file
// loaded. Throws InputError naming `where` when it is missing, not loadable, has no entry
// point, or registers a component name that already exists.
std::string loadPlugin(const std::string& name, const std::string& sceneDir, const SourceLocation& where);
bool isPluginLoaded(const std::string& name);

}  // namespace sutura
