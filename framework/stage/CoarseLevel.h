#pragma once
// Grid sequencing (nested iteration): a scene is first solved on coarser meshes of the same
// body (the same scene with a few overrides, e.g. breast.resolution=13 for 25), and each stage
// of the fine scene then starts from the same stage's coarse solution, interpolated at its
// rest nodes (DisplacementTransfer.h), instead of from its own initial guess. Newton then needs
// about as many iterations as on the coarse mesh near the solution, where from a geometric guess
// it needs more with every refinement (docs/studies/speed.md, "Grid sequencing").
//
// The coarse scene runs only its stages (MechanicalState components): no exporter writes.
#include <string>

#include "framework/core/Scene.h"

namespace sutura {

// Solves the stages of `coarse` (linked and initialised) in document order; `context`
// collects their convergence. A stage that did not converge still hands its last state on.
void solveStagesOnly(Scene& coarse, RunContext& context);

// Hands each solved stage of `coarse` to the stage of `fine` at the same path (e.g.
// /suture/state), to start from; `levelName` says which level in messages. Returns how many
// stages were handed over. A stage of `fine` with no solved counterpart starts as it would.
int handOverCoarseSolutions(const Scene& coarse, Scene& fine, const std::string& levelName);

}  // namespace sutura
