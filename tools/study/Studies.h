#pragma once
// The study subcommands. Each writes its markdown report (and pictures) and returns the
// exit code: 0 done, 1 some run did not converge or failed (the report says which).
#include <string>

#include "tools/study/StudyOptions.h"

namespace sutura::study {

int runConvergenceStudy(const StudyOptions& options, const std::string& command);
int runSymmetryStudy(const StudyOptions& options, const std::string& command);
int runSweepStudy(const StudyOptions& options, const std::string& command);
int runSpeedStudy(const StudyOptions& options, const std::string& command);
int runFamiliesStudy(const StudyOptions& options, const std::string& command);

}  // namespace sutura::study
