#include "framework/stage/CoarseLevel.h"

#include <map>

#include "framework/stage/MechanicalState.h"

namespace sutura {

void solveStagesOnly(Scene& coarse, RunContext& context) {
  coarse.run(context, [](const Component& c) { return dynamic_cast<const MechanicalState*>(&c) != nullptr; });
}

int handOverCoarseSolutions(const Scene& coarse, Scene& fine, const std::string& levelName) {
  std::map<std::string, const MechanicalState*> solved;
  for (Component* c : coarse.components())
    if (const auto* s = dynamic_cast<const MechanicalState*>(c); s && s->solved()) solved[s->path()] = s;
  int handed = 0;
  for (Component* c : fine.components()) {
    auto* s = dynamic_cast<MechanicalState*>(c);
    if (!s) continue;
    const auto found = solved.find(s->path());
    if (found == solved.end()) continue;
    const MechanicalState& from = *found->second;
    s->startFromCoarse({from.mesh(), from.positions(), from.path() + " of " + levelName, from.converged()});
    ++handed;
  }
  return handed;
}

}  // namespace sutura
