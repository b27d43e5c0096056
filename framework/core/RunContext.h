#pragma once
// What a component's run() gets: where to write results, where to report, and how to say
// that a solver did not converge (the program then exits 3, and still writes its outputs).
#include <filesystem>
#include <string>
#include <vector>

#include "framework/base/Error.h"
#include "framework/core/OutputName.h"

namespace sutura {

class Messages;

// One file an exporter wrote, so that the run's index (results.pvd, report.html) lists it.
struct OutputRecord {
  std::string stage;  // stage name ("suture"); empty for whole-run files
  std::string kind;   // "volume", "surface", "rest", "restSurface", "picture", "metrics"
  std::string file;   // relative to outputDir()
};

class RunContext {
 public:
  RunContext(std::filesystem::path outputDir, Messages& messages, bool stderrIsTerminal = false)
      : outputDir_(std::move(outputDir)), messages_(&messages), stderrIsTerminal_(stderrIsTerminal) {}

  // A temporary folder, renamed to the final output folder when the whole run is done.
  // Exists when run() is called.
  const std::filesystem::path& outputDir() const { return outputDir_; }
  // outputDir() / fileName. `fileName` must be a plain name (OutputName.h): InputError
  // otherwise, so that nothing is ever written outside the results folder.
  std::filesystem::path outputFile(const std::string& fileName) const {
    if (std::string why = outputNameProblem(fileName); !why.empty()) throw InputError(why);
    return outputDir_ / fileName;
  }
  Messages& messages() const { return *messages_; }
  // True when progress bars make sense.
  bool stderrIsTerminal() const { return stderrIsTerminal_; }

  // A solver stopped without meeting its tolerance: the run goes on, outputs are written
  // and marked, and the program exits 3.
  void markNotConverged(std::string reason) { notConverged_.push_back(std::move(reason)); }
  bool converged() const { return notConverged_.empty(); }
  const std::vector<std::string>& notConvergedReasons() const { return notConverged_; }

  // Files written so far, in the order they were written.
  void recordOutput(OutputRecord record) { outputs_.push_back(std::move(record)); }
  const std::vector<OutputRecord>& outputs() const { return outputs_; }
  bool hasOutput(const std::string& file) const {
    for (const auto& o : outputs_)
      if (o.file == file) return true;
    return false;
  }

 private:
  std::filesystem::path outputDir_;
  Messages* messages_;
  bool stderrIsTerminal_;
  std::vector<std::string> notConverged_;
  std::vector<OutputRecord> outputs_;
};

}  // namespace sutura
