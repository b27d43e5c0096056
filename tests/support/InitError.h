#pragma once
// The message of the InputError that initialising a scene (given as XML text, read as file
// `fileName`) throws, or "" when link and init succeed: for tests of init-time checks.
#include <string>

#include "framework/core/SceneLoader.h"

namespace sutura::test {
inline std::string initError(const std::string& xml, const std::string& fileName) {
  auto scene = loadSceneFromString(xml, fileName);
  scene->link();
  try {
    scene->init();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace sutura::test
