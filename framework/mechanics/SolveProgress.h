#pragma once
// Progress of a solve on stderr: one line per iteration (iteration, energy, residual,
// step, min det F, elapsed time) and, on a terminal once a solve lasts over a second, a
// bar of the residual's progress toward the tolerance; then one summary line.
#include <chrono>
#include <iosfwd>
#include <string>

#include "framework/mechanics/Minimizer.h"

namespace sutura {

class SolveProgress {
 public:
  SolveProgress(std::string stage, std::ostream& out, bool terminal);
  void iteration(const IterationRecord& record);
  void summary(const SolveReport& report, int unknowns);

 private:
  std::string bar(double residual) const;
  std::string stage_;
  std::ostream& out_;
  bool terminal_;
  double firstResidual_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace sutura
