// libFuzzer harness for the VTK XML .vtu reader (ASCII data arrays). Built and run by
// tools/fuzz (target vtu_reader), seeded from tests/data/meshes/**/*.vtu.
#include "framework/mechanics/mesh/VtkReader.h"
#include "tools/fuzzers/FuzzReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sutura::fuzz::fuzzReader(data, size, [](std::string text) {
    sutura::mesh::VtkReadOptions options;
    (void)sutura::mesh::parseVtu(text, "fuzz.vtu", options);
  });
}
