#include "framework/core/RequiredPlugin.h"

#include "framework/core/PluginLoader.h"

namespace sutura {

RequiredPlugin::RequiredPlugin() {
  name_.setHelp(
      "The component library to load: libNAME.so, searched in the --plugin-dir folders, the absolute "
      "folders of SUTURA_PLUGIN_PATH, then the lib/ folder of the sutura build (never the scene's folder). A "
      "plugin is code: loading one is trusting it");
}

void RequiredPlugin::load() {
  if (!nameField().isSet())
    fail("name", "which plugin? e.g. <RequiredPlugin name=\"myplugin\"/> loads libmyplugin.so");
  try {
    loadedFile_ = loadPlugin(name(), location());
  } catch (const InputError& e) {
    fail(nameField(), e.message());
  }
}

void RequiredPlugin::init() {
  // Loaded while the scene was read; a RequiredPlugin made in C++ loads here.
  if (loadedFile_.empty()) load();
}

SUTURA_REGISTER_COMPONENT(
    RequiredPlugin, "RequiredPlugin", "core",
    "Loads the component library libNAME.so, so that the elements after it can use its components");

}  // namespace sutura
