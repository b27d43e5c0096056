#pragma once
#include <string>
#include <vector>

namespace sutura::cli {

// `sutura check SCENE [--set ...]`: parse, link and init (meshes are built and checked);
// solve nothing, write nothing; print a summary. Returns 0; input errors are thrown.
int runCheckCommand(const std::vector<std::string>& args);

}  // namespace sutura::cli
