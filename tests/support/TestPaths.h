#pragma once
#include <string>

namespace sutura::test {
// Folder of committed test inputs (meshes, scenes).
inline std::string dataPath(const std::string& relative) {
  return std::string(SUTURA_TEST_DATA_DIR) + "/" + relative;
}
// Top of the source tree (scenes/, tests/references/).
inline std::string sourcePath(const std::string& relative) {
  return std::string(SUTURA_SOURCE_DIR) + "/" + relative;
}
// The built command-line program.
inline std::string suturaProgram() { return std::string(SUTURA_BINARY_DIR) + "/bin/sutura"; }
}  // namespace sutura::test
