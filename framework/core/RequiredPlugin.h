#pragma once
// <RequiredPlugin name="x"/>: the scene needs the component library libx.so. The loader
// loads it as soon as the element is read, so that the elements after it can use it.
#include "framework/core/Component.h"

namespace sutura {

class RequiredPlugin : public Component {
 public:
  RequiredPlugin();
  // Loads the library named by the "name" field (called by the loader right after parsing),
  // from the folders of PluginLoader.h (never the scene's folder).
  void load();
  const std::string& loadedFile() const { return loadedFile_; }
  void init() override;

 private:
  std::string loadedFile_;
};

}  // namespace sutura
