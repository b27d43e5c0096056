// libFuzzer harness for the Gmsh .msh reader (versions 2.2 and 4.1, ASCII). Built and run by
// tools/fuzz (target gmsh_reader), seeded from tests/data/meshes/**/*.msh.
#include "framework/mechanics/mesh/GmshReader.h"
#include "tools/fuzzers/FuzzReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sutura::fuzz::fuzzReader(
      data, size, [](std::string text) { (void)sutura::mesh::parseGmsh(std::move(text), "fuzz.msh"); });
}
