#include "components/loaders/VtkLoader.h"

#include <charconv>

#include "framework/mechanics/mesh/VtkReader.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    VtkLoader, "VtkLoader", "loader",
    "Tetrahedral mesh from a VTK legacy (.vtk) or XML (.vtu) ASCII unstructured grid, tag arrays as regions");

void VtkLoader::init() {
  mesh::VtkReadOptions options;
  options.cellTags = cellTags();
  options.pointTags = pointTags();
  for (const std::string& word : regionNames()) {
    const size_t eq = word.find('=');
    long long tag = 0;
    const char* end = word.data() + (eq == std::string::npos ? 0 : eq);
    const auto [ptr, ec] = std::from_chars(word.data(), end, tag);
    if (eq == std::string::npos || eq == 0 || eq + 1 == word.size() || ec != std::errc() || ptr != end)
      fail(regionNames, "'" + word + "' is not of the form tag=name (e.g. 2=skin)");
    if (tag == 0) fail(regionNames, "tag 0 means \"no region\" and cannot be named");
    if (!options.regionNames.emplace(tag, word.substr(eq + 1)).second)
      fail(regionNames, "tag " + std::to_string(tag) + " is named twice");
  }
  const std::string path = file().resolved();
  requireReadableFile(file, path);
  TetMesh mesh = guardedRead("file", [&] { return mesh::readVtk(path, options); });
  scale(mesh, scaleField());
  setMesh(std::move(mesh), "file");
}

}  // namespace sutura
