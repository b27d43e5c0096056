// libFuzzer harness for the regression-reference reader (tests/references/*.ref). Built and
// run by tools/fuzz (target reference_reader), seeded from tests/references.
#include "framework/regression/SceneSnapshot.h"
#include "tools/fuzzers/FuzzReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sutura::fuzz::fuzzReader(data, size,
                                  [](std::string text) { (void)sutura::parseReference(text, "fuzz.ref"); });
}
