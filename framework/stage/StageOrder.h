#pragma once
// Components run in document order: a component that uses another stage's solved state (a
// stage's rest shape, an exporter's state, a guess from another stage) must come after it.
// Checked at init, before any stage is solved.
#include <string>

#include "framework/core/Component.h"
#include "framework/core/Link.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {

// Fails, naming `user` and the link's field, when the state behind `link` runs after `user`:
// "state /s comes later in the scene, so it is not solved " + `consequence`.
void requireEarlierState(const Component& user, const Link<MechanicalState>& link,
                         const std::string& consequence);

}  // namespace sutura
