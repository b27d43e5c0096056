#pragma once
// The scene `sutura run` runs when none is given.
#include <string>

namespace sutura::cli {

// scenes/reduction_symmetric.xml of the source tree (the paper's symmetric case), or, until
// that exists, scenes/demo_block.xml. Throws InputError saying what is missing.
std::string defaultScene();

}  // namespace sutura::cli
