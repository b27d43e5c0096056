// `sutura regress [--update] [--list FILE] [--suite quick|full|all] [SCENE...]`: runs the
// scene regression tests of tests/regression.list against tests/references/ and prints a
// table (framework/regression for the list, the reference files and the comparison).
#include "tools/cli/RegressCommand.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include "framework/base/Error.h"
#include "framework/base/PrintableText.h"
#include "framework/base/Progress.h"
#include "framework/core/Factory.h"
#include "framework/regression/RegressionCompare.h"
#include "framework/regression/RegressionList.h"
#include "framework/regression/RegressionRun.h"
#include "tools/cli/CommandLine.h"
#include "tools/cli/ExitCodes.h"

namespace fs = std::filesystem;
using namespace sutura;
using namespace sutura::cli;

namespace {

struct RegressArguments {
  bool update = false;
  std::string list = std::string(SUTURA_SOURCE_DIR) + "/tests/regression.list";
  std::string suite = "all";
  std::vector<std::string> scenes;
  bool help = false;
};

const char* kRegressUsage =
    "usage: sutura regress [--update] [--list FILE] [--suite quick|full|all] [SCENE...]\n"
    "  Runs the scene regression tests of the list (default: tests/regression.list of the source tree)\n"
    "  against their references and prints scene, stage, max abs/rel difference and status.\n"
    "  SCENE...        test names of the list (default: every test of the suite)\n"
    "  --suite S       quick, full or all (default all; only without SCENE)\n"
    "  --update        rewrite the references of the tests run (after checking the new result);\n"
    "                  a run that did not converge is never written\n"
    "  exit code 0 when every stage passed, 1 otherwise\n";

RegressArguments parseArguments(const std::vector<std::string>& args) {
  RegressArguments a;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&](const char* option) {
      if (i + 1 >= args.size()) throw UsageError(std::string("regress: ") + option + " needs a value");
      return args[++i];
    };
    if (arg == "--update")
      a.update = true;
    else if (arg == "--list")
      a.list = value("--list");
    else if (arg == "--suite") {
      a.suite = value("--suite");
      if (a.suite != "quick" && a.suite != "full" && a.suite != "all")
        throw UsageError("regress: --suite is quick, full or all, not '" + a.suite + "'");
    } else if (arg == "--help" || arg == "-h") {
      a.help = true;
    } else if (!arg.empty() && arg[0] == '-')
      throw UsageError("regress: unknown option '" + arg + "'");
    else
      a.scenes.push_back(arg);
  }
  return a;
}

// The entries to run: the named ones (by name, or by scene file), else every one of the suite.
std::vector<const RegressionEntry*> selectEntries(const RegressionList& list, const RegressArguments& a) {
  std::vector<const RegressionEntry*> chosen;
  if (a.scenes.empty()) {
    for (const auto& e : list.entries)
      if (a.suite == "all" || a.suite == regressionSuiteName(e.suite)) chosen.push_back(&e);
    return chosen;
  }
  std::vector<std::string> names;
  for (const auto& e : list.entries) names.push_back(e.name);
  for (const std::string& s : a.scenes) {
    const std::string name = fs::path(s).extension() == ".xml" ? fs::path(s).stem().string() : s;
    if (const RegressionEntry* e = list.find(name)) {
      chosen.push_back(e);
    } else if (const RegressionExclusion* x = list.findExclusion(name)) {
      throw InputError("scene '" + name + "' is excluded from the regression tests: " + x->reason,
                       SourceLocation{list.file, x->line});
    } else {
      throw InputError("no regression test named '" + name + "' in " + list.file + didYouMean(name, names));
    }
  }
  return chosen;
}

// Keeps the scenes' own stdout (exporter summaries) and their solver progress out of the
// table while they run: the table says what passed, `sutura run` shows a scene's solve.
class SilencedStdout {
 public:
  SilencedStdout() : saved_(std::cout.rdbuf(nullptr)), mode_(Progress::mode()) {
    Progress::setMode(Progress::Mode::Quiet);
  }
  ~SilencedStdout() {
    std::cout.rdbuf(saved_);
    std::cout.clear();  // writes into no buffer set badbit
    Progress::setMode(mode_);
  }
  SilencedStdout(const SilencedStdout&) = delete;
  SilencedStdout& operator=(const SilencedStdout&) = delete;

 private:
  std::streambuf* saved_;
  Progress::Mode mode_;
};

std::string sci(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3e", v);
  return buffer;
}

}  // namespace

int runRegressCommand(const std::vector<std::string>& args) {
  const RegressArguments a = parseArguments(args);
  if (a.help) {
    std::cout << kRegressUsage;
    return kSuccess;
  }
  const RegressionList list = readRegressionList(a.list);
  const std::vector<const RegressionEntry*> entries = selectEntries(list, a);
  if (entries.empty()) {
    std::cout << "regress: no scene to run in " << list.file << '\n';
    return kSuccess;
  }
  std::vector<RegressionRow> rows;
  std::vector<std::string> notes;
  for (const RegressionEntry* entry : entries) {
    const std::string refPath = list.referencePath(*entry);
    Progress::event("regress", "running " + entry->name + " (" + entry->scenePath + ")");
    SceneSnapshot run;
    try {
      SilencedStdout quiet;
      run = runRegressionEntry(*entry);
    } catch (const InputError& e) {
      rows.push_back({entry->name, "-", 0, 0, RegressionStatus::Error, e.what()});
      continue;
    } catch (const std::exception& e) {  // one broken scene must not hide the others' results
      rows.push_back(
          {entry->name, "-", 0, 0, RegressionStatus::Error, std::string("internal error: ") + e.what()});
      continue;
    }
    const bool haveReference = fs::exists(refPath);
    if (a.update) {
      // A reference records an equilibrium: a run that did not converge is never one.
      bool converged = true;
      for (const auto& s : run.stages)
        if (!s.converged) {
          converged = false;
          rows.push_back({entry->name, s.name, 0, 0, RegressionStatus::Fail,
                          "did not converge, reference not written: " + s.message});
        }
      if (!converged) continue;
      std::string change = "created";
      std::vector<RegressionRow> diff;
      if (haveReference) {
        try {
          const SceneSnapshot old = readReferenceFile(refPath);
          diff = compareSnapshots(old, run, RegressionTolerance{0, 0}, entry->stages);
          std::ifstream file(refPath, std::ios::binary);
          const std::string oldText((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
          if (oldText == formatReference(run))
            change = "unchanged";
          else if (formatReference(old) == formatReference(run))
            change = "rewritten in the current format, every value unchanged";
          else {
            double maxAbs = 0, maxRel = 0;
            for (const auto& r : diff) {
              maxAbs = std::max(maxAbs, r.maxAbsDiff);
              maxRel = std::max(maxRel, r.maxRelDiff);
            }
            change = "updated: positions moved by up to " + sci(maxAbs) + " m, largest relative change " +
                     sci(maxRel);
            for (const auto& r : diff)
              if (r.status != RegressionStatus::Pass) change += "; " + r.stage + ": " + r.detail;
          }
        } catch (const InputError& e) {
          change = std::string("replaced an unreadable reference (") + e.what() + ")";
        }
      }
      if (change != "unchanged") writeReferenceFile(refPath, run);
      notes.push_back(entry->name + ": " + refPath + " " + change);
      for (const auto& s : run.stages) {
        RegressionRow row{entry->name, s.name, 0, 0, RegressionStatus::Pass, change};
        for (const auto& d : diff)
          if (d.stage == s.name) {
            row.maxAbsDiff = d.maxAbsDiff;  // the change against the old reference
            row.maxRelDiff = d.maxRelDiff;
            row.detail = d.status == RegressionStatus::Pass ? change : "updated: " + d.detail;
          }
        rows.push_back(std::move(row));
      }
      continue;
    }
    if (!haveReference) {
      std::string detail =
          "no reference " + refPath + "; check the result, then run: sutura regress --update " + entry->name;
      for (const auto& s : run.stages)
        if (!s.converged) detail += "; note: stage " + s.name + " did not converge (" + s.message + ")";
      rows.push_back({entry->name, "-", 0, 0, RegressionStatus::Missing, detail});
      continue;
    }
    try {
      const SceneSnapshot reference = readReferenceFile(refPath);
      for (auto& row : compareSnapshots(reference, run, entry->tolerance, entry->stages))
        rows.push_back(std::move(row));
    } catch (const InputError& e) {
      rows.push_back({entry->name, "-", 0, 0, RegressionStatus::Error, e.what()});
    }
  }
  // The details quote files (references, scenes): never raw to the terminal.
  std::cout << printableMessage(formatRegressionTable(rows), 1u << 20);
  for (const auto& n : notes) std::cout << printableMessage(n) << '\n';
  const bool ok = allPassed(rows);
  int failed = 0;
  for (const auto& r : rows) failed += r.status != RegressionStatus::Pass;
  std::cout << (ok ? "regress: all " + std::to_string(rows.size()) + " stage(s) passed"
                   : "regress: " + std::to_string(failed) + " of " + std::to_string(rows.size()) +
                         " stage(s) failed")
            << '\n';
  return ok ? kSuccess : kInputError;
}
