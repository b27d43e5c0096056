// Registration of the framework's MechanicalState (the class lives in framework/mechanics
// so that exporters and stages can use it without depending on components).
#include "framework/stage/MechanicalState.h"

namespace sutura {
SUTURA_REGISTER_COMPONENT(
    MechanicalState, "MechanicalState", "mechanics",
    "Positions a stage solves for: rest shape, initial guess, solved state (solved by the node's solver)");
}  // namespace sutura
