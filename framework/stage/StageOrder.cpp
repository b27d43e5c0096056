#include "framework/stage/StageOrder.h"

#include "framework/core/Node.h"
#include "framework/core/Scene.h"

namespace sutura {

void requireEarlierState(const Component& user, const Link<MechanicalState>& link,
                         const std::string& consequence) {
  const MechanicalState* state = link.get();
  const Scene* scene = user.node() ? user.node()->scene() : nullptr;
  if (state && scene && !scene->runsBefore(*state, user))
    user.fail(link,
              "state " + state->path() + " comes later in the scene, so it is not solved " + consequence);
}

}  // namespace sutura
