#include "framework/core/RequiredPlugin.h"

#include "framework/core/PluginLoader.h"

namespace sutura {

RequiredPlugin::RequiredPlugin() {
  name_.setHelp(
      "The component library to load: libNAME.so, searched in SUTURA_PLUGIN_PATH, the scene's folder, "
      "then the lib/ folder of the sutura build");
}

void RequiredPlugin::load(const std::string& sceneDir) {
  if (!nameField().isSet())
    fail("name", "which plugin? e.g. <RequiredPlugin name=\"myplugin\"/> loads libmyplugin.so");
  try {
    loadedFile_ = loadPlugin(name(), sceneDir, location());
  } catch (const InputError& e) {
    fail(nameField(), e.message());
  }
}

void RequiredPlugin::init() {
  // Loaded while the scene was read; a RequiredPlugin made in C++ loads here.
  if (loadedFile_.empty()) load({});
}

SUTURA_REGISTER_COMPONENT(
    RequiredPlugin, "RequiredPlugin", "core",
    "Loads the component library libNAME.so, so that the elements after it can use its components");

}  // namespace sutura
