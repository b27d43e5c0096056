#include "tools/cli/DefaultScene.h"

#include <filesystem>

#include "framework/base/Error.h"

namespace sutura::cli {

std::string defaultScene() {
  const std::filesystem::path scenes = std::filesystem::path(SUTURA_SOURCE_DIR) / "scenes";
  const char* candidates[] = {"reduction_symmetric.xml", "demo_block.xml"};
  for (const char* name : candidates) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(scenes / name, ec)) return (scenes / name).string();
  }
  throw InputError("no default scene: neither " + (scenes / candidates[0]).string() + " nor " +
                   (scenes / candidates[1]).string() + " exists; give a scene: sutura run SCENE");
}

}  // namespace sutura::cli
