#pragma once
// What a regression test keeps of a run: per stage, every node's position and the scalar
// results, with the metadata needed to tell why a result moved (version, solver settings,
// mesh size). Written as a reference file under tests/references/<scene>.ref, a text file
// whose doubles are printed with %.17g, so that reading it back gives the same bits.
#include <string>
#include <utility>
#include <vector>

#include "framework/base/Types.h"
#include "framework/regression/RegressionList.h"

namespace sutura {

class Scene;

struct StageSnapshot {
  std::string name;  // stage name (StageNaming.h)
  bool converged = false;
  std::string message;  // the solver's words on why it stopped
  std::string solver;   // "KinsolSolver forceTolerance=1e-08 ..." : class and every setting
  int nodes = 0, tetrahedra = 0;
  // Solver iterations (-1: unknown, e.g. a stage that was not solved). Compared: a stage
  // that needs more than RegressionTolerance::allowedIterations of the reference's fails.
  int iterations = -1;
  Vector positions;  // 3 * nodes, node-major
  // Compared against the reference: energies, volume, min det F.
  std::vector<std::pair<std::string, double>> scalars;
  // Kept for the record, never compared (they may change with no change of the result):
  // final residual, constraint residual, unknowns.
  std::vector<std::pair<std::string, double>> info;
};

struct SceneSnapshot {
  std::string scene;              // the regression entry's name
  std::string file;               // scene file as written in the list
  std::string version;            // sutura version that wrote it
  RegressionTolerance tolerance;  // of the list when written (for the record; the list's current one is used)
  std::vector<std::string> overrides;
  std::vector<StageSnapshot> stages;

  const StageSnapshot* stage(const std::string& name) const;
};

// The snapshot of a scene that has run: every MechanicalState, or those named in `stages`
// (InputError listing the stages when one is unknown). A state that was not solved is a
// stage that did not converge.
SceneSnapshot snapshotScene(const Scene& scene, const std::vector<std::string>& stages = {});

// Reference file text and back. Reading throws InputError naming fileName:line. The
// format is "sutura-reference 2" (a stage line `iterations N`); files of format 1, which
// kept the count as `info iterations N`, are still read.
std::string formatReference(const SceneSnapshot& snapshot);
// A key as the file holds it (one word: blanks become '_'), a value on one line.
std::string referenceWord(std::string s);
std::string referenceLine(std::string s);
SceneSnapshot parseReference(const std::string& text, const std::string& fileName);
SceneSnapshot readReferenceFile(const std::string& path);
// Writes to a temporary name beside `path`, then renames (never a half-written reference).
void writeReferenceFile(const std::string& path, const SceneSnapshot& snapshot);

}  // namespace sutura
