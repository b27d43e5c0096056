#pragma once
#include <string>

namespace sutura::cli {

// The text of `sutura --help`.
std::string usageText();
// "sutura 0.1.0"
std::string versionText();

}  // namespace sutura::cli
