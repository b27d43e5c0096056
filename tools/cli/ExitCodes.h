#pragma once
// The program's exit codes (README "Exit codes"): scripts and tests rely on them.
namespace sutura::cli {

enum ExitCode : int {
  kSuccess = 0,
  kInputError = 1,     // a scene, mesh or parameter the user gave is wrong
  kUsageError = 2,     // the command line is wrong
  kNotConverged = 3,   // a solver stopped short of its tolerance; outputs are still written
  kInternalError = 4,  // a defect of sutura
};

}  // namespace sutura::cli
