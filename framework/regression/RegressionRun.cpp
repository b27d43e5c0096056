#include "framework/regression/RegressionRun.h"

#include <cstdlib>
#include <filesystem>
#include <string>

#include "framework/base/Error.h"
#include "framework/core/SceneLoader.h"

namespace fs = std::filesystem;

namespace sutura {
namespace {

// A fresh folder under the system's temporary folder, removed with its contents on scope exit.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "sutura-regress-XXXXXX").string();
    if (!::mkdtemp(pattern.data()))
      throw InputError("cannot create a temporary folder in " + fs::temp_directory_path().string());
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

SceneSnapshot runAndSnapshot(Scene& scene, const std::vector<std::string>& stages) {
  scene.link();
  scene.init();
  TemporaryFolder folder;
  RunContext context(folder.path(), scene.messages(), false);
  scene.run(context);
  return snapshotScene(scene, stages);
}

SceneSnapshot runRegressionEntry(const RegressionEntry& entry) {
  LoadOptions options;
  for (const std::string& o : entry.overrides) options.overrides.push_back(parseFieldOverride(o));
  std::unique_ptr<Scene> scene = loadScene(entry.scenePath, options);
  SceneSnapshot snapshot = runAndSnapshot(*scene, entry.stages);
  snapshot.scene = entry.name;
  snapshot.file = entry.file;
  snapshot.tolerance = entry.tolerance;
  snapshot.overrides = entry.overrides;
  return snapshot;
}

}  // namespace sutura
