#pragma once
// `sutura regress ...`: scene regression tests against tests/references/ (written in
// RegressCommand.cpp). Returns the exit code.
#include <string>
#include <vector>

int runRegressCommand(const std::vector<std::string>& args);
