#pragma once
// Progress of a solve on stderr (Progress.h): one event per iteration (iteration, energy,
// residual, step, min det F over the elements of every
// energy term, "min detF(all terms)": skin triangles' area ratio included, elapsed time), on a
// terminal one line redrawn with a bar of the residual's progress toward the tolerance;
// then one summary line that stays.
#include <chrono>
#include <string>

#include "framework/mechanics/Minimizer.h"

namespace sutura {

class SolveProgress {
 public:
  explicit SolveProgress(std::string stage);
  void iteration(const IterationRecord& record);
  void summary(const SolveReport& report, int unknowns);

 private:
  std::string bar(double residual) const;
  std::string stage_;
  double firstResidual_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace sutura
