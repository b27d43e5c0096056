#pragma once
#include <string>
#include <vector>

namespace sutura::cli {

// `sutura run [SCENE] [--set path.field=value]... [--out DIR]`: load, link, init and run the
// scene; results go to DIR (default out/<scene stem>), written to a temporary folder and
// renamed into place. Returns the exit code (0, or 3 when a solver did not converge);
// input errors are thrown (InputError), usage errors too (UsageError).
int runRunCommand(const std::vector<std::string>& args);

}  // namespace sutura::cli
