#pragma once
// Solving one stage: gather the node's force fields and constraint mappings, compose the
// constraints into x = P X + c, project the initial guess, minimise with the node's
// solver, and record everything outputs need.
#include "framework/core/RunContext.h"
#include "framework/mechanics/MechanicalState.h"

namespace sutura {

// Solves the stage of `state`'s node. A solver that does not converge leaves its last
// iterate in the state, marks the run as not converged (exit 3) and returns normally.
void solveStage(MechanicalState& state, RunContext& context);

}  // namespace sutura
