#pragma once
#include <string>
#include <vector>

namespace sutura::cli {

// `sutura help COMPONENT [--plugin NAME]...`: every field of a component with its type,
// default, unit, limits and help text. An unknown name is a usage error (with suggestions).
int runHelpCommand(const std::vector<std::string>& args);

}  // namespace sutura::cli
