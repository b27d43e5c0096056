#pragma once
// The list of scene regression tests (tests/regression.list): which scenes are compared
// against a reference, which stages, with which tolerances and field overrides, and which
// scenes are deliberately left out, with the reason. A readable text file:
//
//   # comment (to the end of any line)
//   scenes ../scenes            folder of the scene files, relative to this file (default: its folder)
//   references references      folder of the .ref files, relative to this file (default: references)
//   tolerance abs=1e-9 rel=1e-7   defaults for the scenes below (abs in the quantity's unit: m for positions)
//   tolerance iterations=1.5x+2   solver iterations allowed per stage: 1.5 × the reference's + 2
//
//   scene block_gravity         a test named block_gravity; its file is <scenes>/block_gravity.xml
//     file block_gravity.xml    another file name (several tests may run one file with other sets)
//     suite quick               quick: run by default in ctest; full: only on demand
//     stages all                or stage names (state node paths without the leading '/')
//     tolerance abs=1e-8        overrides the defaults for this scene only
//     set /Gravity.density=1100 a field override, as `sutura run --set` (repeatable)
//
//   exclude reduction_front_rear  the reason, mandatory, to the end of the line
#include <optional>
#include <string>
#include <vector>

namespace sutura {

// Position tolerances: node by node |x - x_ref| <= abs + rel * L, L the reference body's
// bounding-box diagonal. Scalar results: |a - a_ref| <= abs + rel * |a_ref|.
// Solver iterations of a stage: n <= iterationFactor * n_ref + iterationSlack. The default,
// 1.5x + 2, lets a Newton solve of 6 iterations take up to 11 (a changed thread count or
// round-off can cost an iteration or two near the tolerance), while a broken Hessian that
// leaves the result in place but slows Newton down to linear convergence fails. Fewer
// iterations than the reference never fail.
struct RegressionTolerance {
  double absolute = 1e-9;
  double relative = 1e-7;
  double iterationFactor = 1.5;
  double iterationSlack = 2;
  // Largest iteration count a stage may take when its reference took `reference`.
  double allowedIterations(int reference) const { return iterationFactor * reference + iterationSlack; }
};
// "1.5x+2" (as written in lists and references) and back; false when `text` is not of
// the form FACTORx+SLACK with FACTOR >= 1 and SLACK >= 0.
std::string formatIterationTolerance(const RegressionTolerance& tolerance);
bool parseIterationTolerance(const std::string& text, RegressionTolerance& tolerance);

enum class RegressionSuite { Quick, Full };
const char* regressionSuiteName(RegressionSuite suite);  // "quick", "full"

struct RegressionEntry {
  std::string name;                 // unique test name
  std::string file;                 // scene file as written (relative to the scenes folder)
  std::string scenePath;            // absolute, normalised
  std::vector<std::string> stages;  // empty: every stage
  RegressionTolerance tolerance;
  std::vector<std::string> overrides;  // "path.field=value" texts, in order
  RegressionSuite suite = RegressionSuite::Quick;
  int line = 0;  // of the `scene` line
};

struct RegressionExclusion {
  std::string scene;  // scene name (file stem) or file name
  std::string reason;
  int line = 0;
};

struct RegressionList {
  std::string file;          // the list's path ("" when parsed from text without one)
  std::string sceneDir;      // absolute
  std::string referenceDir;  // absolute
  std::vector<RegressionEntry> entries;
  std::vector<RegressionExclusion> exclusions;

  const RegressionEntry* find(const std::string& name) const;
  const RegressionExclusion* findExclusion(const std::string& name) const;
  // <referenceDir>/<name>.ref
  std::string referencePath(const RegressionEntry& entry) const;
};

// Throws InputError naming fileName:line for an unknown keyword, a keyword outside a scene
// block, a bad number, a duplicate name, an exclusion without reason, and the like.
// Relative folders resolve against `baseDir` (the list's folder).
RegressionList parseRegressionList(const std::string& text, const std::string& fileName,
                                   const std::string& baseDir);
// Reads and parses a list file; InputError when it cannot be read.
RegressionList readRegressionList(const std::string& path);

// Scene files (*.xml) of the scenes folder that are neither run by an entry nor excluded:
// every scene must be one or the other.
std::vector<std::string> unlistedScenes(const RegressionList& list);

}  // namespace sutura
