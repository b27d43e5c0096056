#pragma once
// Scenes of one <ScannedBreast> for the scan tests: built from a scan file in mm and the
// element's other attributes, the component found again, and the message of one that fails.
#include <memory>
#include <string>

#include "components/scan/ScannedBreast.h"
#include "framework/base/Error.h"
#include "framework/core/SceneLoader.h"

namespace sutura::test {

// The frame marks of tests/data/scans/sphere_*.stl (a sphere of radius 90 mm about the origin).
inline const char* kSphereMarks = R"(nipple="0 70 0" chestPoint="0 0 0" chestNormal="0 1 0" up="0 0 1")";

inline std::unique_ptr<Scene> scanScene(const std::string& file, const std::string& attributes) {
  auto scene = loadSceneFromString("<Scene><ScannedBreast name=\"breast\" file=\"" + file +
                                   "\" scale=\"0.001\" " + attributes + "/></Scene>");
  scene->linkAndInit();
  return scene;
}

inline const ScannedBreast& breastOf(const Scene& scene) {
  return *dynamic_cast<const ScannedBreast*>(scene.components().front());
}

// The InputError message of a scan scene that must fail; "(no error)" when it does not.
inline std::string scanSceneFailure(const std::string& file, const std::string& attributes) {
  try {
    scanScene(file, attributes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace sutura::test
