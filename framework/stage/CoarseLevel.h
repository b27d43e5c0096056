#pragma once
// Grid sequencing (nested iteration): a scene is first solved on coarser meshes of the same
// body (the same scene with a few overrides, e.g. breast.resolution=13 for 25), and each stage
// of the fine scene then starts from the same stage's coarse solution, interpolated at its
// rest nodes (DisplacementTransfer.h), instead of from its own initial guess. Newton then needs
// about as many iterations as on the coarse mesh near the solution, where from a geometric guess
// it needs more with every refinement (docs/studies/speed.md, "Grid sequencing").
//
// The coarse scene runs only its stages (MechanicalState components): no exporter writes.
#include <functional>
#include <string>
#include <vector>

#include "framework/core/Scene.h"
#include "framework/core/SceneLoader.h"

namespace sutura {

// One coarse level: the overrides added to the scene's own, and how messages name them.
struct CoarseLevel {
  std::vector<FieldOverride> overrides;
  std::string text;  // "breast.resolution=13"
  // Not asked for (defaultCoarseLevels): a level that cannot be built, solved or handed over
  // is a warning, and the stages start from their own guesses; an asked-for level is an error.
  bool optional = false;
};
// "breast.resolution=13;breast.resolutionLeft=7": one level's overrides, separated by ';'.
// Throws InputError when it names none or one is not PATH.FIELD=VALUE.
CoarseLevel parseCoarseLevel(const std::string& text);

// The level `--coarse auto` means: every mesh provider of `fine` that can build its body with
// about half the element layers (MeshProvider::coarserMeshOverrides) does so. Throws
// InputError when none can.
CoarseLevel automaticCoarseLevel(const Scene& fine);

// One level as the command line names it: "auto" (automaticCoarseLevel of `fine`) or
// "PATH.FIELD=VALUE;..." (parseCoarseLevel).
CoarseLevel coarseLevelFor(const std::string& text, const Scene& fine);

// A run that names no level gets the automatic one when a stage of the scene has at least
// this many tetrahedra. On the generated breast meshes a start from half the resolution saves
// time at every size measured (5k to 1M tetrahedra), and from about 20k a quarter or more of
// the whole run: 9 + 5 against 5 + 4 Newton iterations at 23k, 12 + 8 against 5 + 8 at 113k
// (docs/studies/speed.md, "Grid sequencing"). Smaller scenes, which run in well under a
// second, keep the path of their own guesses.
constexpr long kDefaultCoarseTetrahedra = 20000;

// The levels of a run that names none, and the line that says why (empty when the scene is
// small: nothing to say).
struct DefaultCoarseLevels {
  std::vector<CoarseLevel> levels;  // the automatic level, or none
  std::string note;
};
// The automatic level when the largest stage mesh of `fine` (linked and initialised) has at
// least `threshold` tetrahedra and some mesh provider can build its body coarser; otherwise
// none (a large scene whose meshes are read from files says so in the note).
DefaultCoarseLevels defaultCoarseLevels(const Scene& fine, long threshold = kDefaultCoarseTetrahedra);

// What the caller wants to see while the levels solve.
struct CoarseLevelHooks {
  std::function<void(const std::string&)> say;  // one line per level; may be empty
  std::function<void(Scene&)> loaded;  // each level's scene, just loaded (to echo messages); may be empty
  bool stderrIsTerminal = false;
};

// Loads `scenePath` with `options` plus each level's overrides in turn (coarsest first),
// links and initialises it (an InputError names the level), hands it the solutions of the
// level before, solves its stages only (solveStagesOnly) and frees the level before; then
// hands the last level's solutions to `fine` (handOverCoarseSolutions). A level that did
// not converge is said, and the next one still starts from it. An optional level that fails
// is a warning of `fine`, and the levels stop there (the last good one is handed over).
void solveCoarseLevels(const std::string& scenePath, const LoadOptions& options,
                       const std::vector<CoarseLevel>& levels, Scene& fine, const CoarseLevelHooks& hooks);

// Solves the stages of `coarse` (linked and initialised) in document order; `context`
// collects their convergence. A stage that did not converge still hands its last state on.
// `label` ("coarse 1") is put before each stage's name in its progress lines.
void solveStagesOnly(Scene& coarse, RunContext& context, const std::string& label = "");

// Hands each solved stage of `coarse` to the stage of `fine` at the same path (e.g.
// /suture/state), to start from; `levelName` says which level in messages. Returns how many
// stages were handed over. A stage of `fine` with no solved counterpart starts as it would.
// With `optional`, a stage that cannot start from its coarse solution (a node too far outside
// the coarse mesh) warns and starts from its own guess instead of failing.
int handOverCoarseSolutions(const Scene& coarse, Scene& fine, const std::string& levelName,
                            bool optional = false);

}  // namespace sutura
