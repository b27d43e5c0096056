// The `sutura` program: dispatches to one command per file and maps errors to exit codes.
#include <unistd.h>

#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "framework/base/Error.h"
#include "framework/base/PrintableText.h"
#include "framework/base/Progress.h"
#include "tools/cli/CheckCommand.h"
#include "tools/cli/CommandLine.h"
#include "tools/cli/ComponentsCommand.h"
#include "tools/cli/ExitCodes.h"
#include "tools/cli/HelpCommand.h"
#include "tools/cli/InterruptCleanup.h"
#include "tools/cli/RegressCommand.h"
#include "tools/cli/RunCommand.h"
#include "tools/cli/Usage.h"

namespace {

using namespace sutura::cli;

int dispatch(const std::vector<std::string>& args) {
  if (args.empty()) throw UsageError("no command given");
  const std::string& command = args.front();
  std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "--help" || command == "-h") {
    std::cout << usageText();
    return kSuccess;
  }
  if (command == "--version") {
    std::cout << versionText() << '\n';
    return kSuccess;
  }
  if (command == "run") return runRunCommand(rest);
  if (command == "check") return runCheckCommand(rest);
  if (command == "components") return runComponentsCommand(rest);
  if (command == "help") {
    if (rest.empty()) {
      std::cout << usageText();
      return kSuccess;
    }
    return runHelpCommand(rest);
  }
  if (command == "regress") return runRegressCommand(rest);
  throw UsageError("unknown command '" + command + "'");
}

}  // namespace

int main(int argc, char** argv) {
  installInterruptCleanup();  // first: before any thread exists
  std::vector<std::string> args(argv + 1, argv + argc);
  // Progress of long phases: a redrawn line on a terminal, one line per event in logs.
  sutura::Progress::setMode(::isatty(STDERR_FILENO) ? sutura::Progress::Mode::Redraw
                                                    : sutura::Progress::Mode::Lines);
  try {
    return dispatch(args);
  } catch (const UsageError& e) {
    std::cerr << "sutura: " << sutura::printableMessage(e.what()) << "\nsee sutura --help\n";
    return kUsageError;
  } catch (const sutura::InputError& e) {
    std::cerr << "error: " << sutura::printableMessage(e.what()) << '\n';
    return kInputError;
  } catch (const sutura::ConvergenceError& e) {
    std::cerr << "not converged: " << sutura::printableMessage(e.what()) << '\n';
    return kNotConverged;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return kInternalError;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << sutura::printableMessage(e.what())
              << "\nthis is a defect of sutura; please report it with the scene\n";
    return kInternalError;
  }
}
