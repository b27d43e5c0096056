#pragma once
// Reads an XML scene (tinyxml2): <Scene> is the root node, <Node name="..."> a child node,
// <Include file="other.xml"/> splices the children of another scene's <Scene> here, every
// other element is a component (element name = registered name, attributes = fields).
// <RequiredPlugin name="x"/> loads libx.so at once, so that later elements can use it.
// Then applies --set overrides. Every problem is an InputError naming file:line.
#include <memory>
#include <string>
#include <vector>

#include "framework/core/Scene.h"

namespace sutura {

// One --set: "node/sub/Component.field=value" (path from the root, leading '/' optional).
struct FieldOverride {
  std::string path;   // "suture/NeoHookean"
  std::string field;  // "mu"
  std::string value;  // "1000"
  std::string text;   // as given, for messages
};
// Throws InputError when the text is not of the form path.field=value.
FieldOverride parseFieldOverride(const std::string& text);

struct LoadOptions {
  std::vector<FieldOverride> overrides;
  bool allowPlugins = true;  // false: <RequiredPlugin> is an error (fuzzing)
};

std::unique_ptr<Scene> loadScene(const std::string& file, const LoadOptions& options = {});
// `fileName` names the text in messages; relative paths in it resolve against its folder
// (the working directory when it has none).
std::unique_ptr<Scene> loadSceneFromString(const std::string& xml, const std::string& fileName = "<string>",
                                           const LoadOptions& options = {});
// Applies one override to a loaded (not yet linked) scene. Throws InputError with the
// closest names when the path names no node, component or field.
void applyOverride(Scene& scene, const FieldOverride& override);

}  // namespace sutura
