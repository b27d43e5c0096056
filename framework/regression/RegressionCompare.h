#pragma once
// Comparison of a run's snapshot with its reference, one table row per stage.
#include <string>
#include <vector>

#include "framework/regression/SceneSnapshot.h"

namespace sutura {

enum class RegressionStatus { Pass, Fail, Missing, Error };
const char* regressionStatusName(RegressionStatus status);  // "ok", "FAIL", "MISSING", "ERROR"

struct RegressionRow {
  std::string scene;
  std::string stage;      // "-" when the row is about the whole scene
  double maxAbsDiff = 0;  // m: largest node position difference
  double maxRelDiff = 0;  // largest of position difference / body size and scalar relative differences
  RegressionStatus status = RegressionStatus::Pass;
  std::string detail;            // why it failed, or what was worst
  int iterations = -1;           // of the run's stage (-1: not compared)
  int referenceIterations = -1;  // of the reference's stage
};

// One row per stage of `stages` (empty: every stage of the reference and of the run).
// A stage fails when it did not converge in the run, is missing on either side, has another
// node count, a position or scalar is outside `tolerance`, or its solver took more
// iterations than tolerance.allowedIterations of the reference's (RegressionList.h for the rules).
std::vector<RegressionRow> compareSnapshots(const SceneSnapshot& reference, const SceneSnapshot& actual,
                                            const RegressionTolerance& tolerance,
                                            const std::vector<std::string>& stages = {});

// The table printed by `sutura regress`: scene, stage, max abs diff, max rel diff, status, detail.
std::string formatRegressionTable(const std::vector<RegressionRow>& rows);

bool allPassed(const std::vector<RegressionRow>& rows);

}  // namespace sutura
