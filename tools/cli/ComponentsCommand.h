#pragma once
#include <string>
#include <vector>

namespace sutura::cli {

// `sutura components [--plugin NAME]...`: every registered component, one line each,
// grouped by category.
int runComponentsCommand(const std::vector<std::string>& args);

}  // namespace sutura::cli
