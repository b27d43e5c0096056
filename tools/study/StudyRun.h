#pragma once
// One run of a scene for a study: loaded with --set style overrides (optionally with its
// solver element swapped and its file exporters dropped), solved in a temporary folder,
// and reduced to the numbers the studies compare, per stage. The solvers' per-iteration
// progress is silenced; the caller prints one line per run.
#include <optional>
#include <string>
#include <vector>

#include "framework/base/Types.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura::study {

struct RunRequest {
  std::string scene;                   // scene file
  std::vector<std::string> overrides;  // "node/component.field=value"
  std::string solverElement;           // "" keeps the scene's; else e.g. "DynamicRelaxationSolver"
  // Coarse levels (`sutura run --coarse`: "auto" or "PATH.FIELD=VALUE;..."), coarsest first:
  // the stages start from them. Their solves count in the run's wall time, not in the stages'.
  std::vector<std::string> coarse;
};

struct CurveNumbers {
  double length = 0;        // m
  double maxDeviation = 0;  // m, largest distance from the chord
};

struct StageNumbers {
  std::string name;  // "suture", "gravity"
  bool converged = false;
  std::string message;
  int iterations = 0;
  double seconds = 0;  // setup + solve
  // The split (s): the stage's setup (terms, constraint map, scatter plan), the solve, and
  // within the solve assembly (energies, gradients, Hessians) and linear solves.
  double setupSeconds = 0, solveSeconds = 0, assemblySeconds = 0, linearSeconds = 0;
  long factorizations = 0;
  int unknowns = 0;
  int nodes = 0, tets = 0;
  bool hasApex = false;
  Vec3 apexRest = Vec3::Zero(), apex = Vec3::Zero();  // m
  // Volume-weighted mean displacement of the tetrahedra whose rest centroid lies within
  // kApexBallRadius of the apex (when the ball holds one): a regional figure that converges
  // under refinement where the apex node's own displacement, a point value, need not
  // (docs/studies/corner.md).
  std::optional<Vec3> apexBallDisplacement;        // m
  static constexpr double kApexBallRadius = 0.02;  // m
  double projection = 0;                           // max y of the solved nodes, m
  std::optional<CurveNumbers> sutureLeft, sutureRight;
  double volumeBefore = 0, volumeAfter = 0;  // m^3
  double minDetF = 0;
  double energy = 0;     // J
  Vector positions;      // solved, 3N
  Vector restPositions;  // this stage's rest, 3N
};

struct RunResult {
  std::string label;  // for progress lines
  bool loaded = false;
  std::string error;     // when the scene could not be loaded or run
  TetMesh originalMesh;  // the first stage's rest mesh (the generated breast)
  std::vector<StageNumbers> stages;
  double wallSeconds = 0;
  bool converged() const;
  const StageNumbers* stage(const std::string& name) const;
};

// Runs the request; never throws for scene errors (they land in RunResult::error).
// Prints one progress line on stderr: `label`, converged or not, time.
RunResult runStudyScene(const RunRequest& request, const std::string& label);

// "kinsol" -> KinsolSolver, "dr" -> DynamicRelaxationSolver, "cg" -> ConjugateGradientSolver;
// "" for "" ; throws std::invalid_argument otherwise.
std::string solverElementFor(const std::string& shortName);

}  // namespace sutura::study
