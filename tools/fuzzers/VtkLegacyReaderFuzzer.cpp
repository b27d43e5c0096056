// libFuzzer harness for the legacy VTK .vtk reader (versions 2 to 5.1, ASCII). Built and run
// by tools/fuzz (target vtk_legacy_reader), seeded from tests/data/meshes/**/*.vtk.
#include "framework/mechanics/mesh/VtkReader.h"
#include "tools/fuzzers/FuzzReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sutura::fuzz::fuzzReader(data, size, [](std::string text) {
    sutura::mesh::VtkReadOptions options;
    (void)sutura::mesh::parseVtkLegacy(std::move(text), "fuzz.vtk", options);
  });
}
