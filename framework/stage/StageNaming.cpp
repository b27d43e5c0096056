#include "framework/stage/StageNaming.h"

#include <algorithm>

#include "framework/stage/MechanicalState.h"

namespace sutura {

std::string stageName(const MechanicalState& state) {
  const Node* node = state.node();
  if (!node || node->path() == "/") return state.name();
  return node->path().substr(1);
}

std::string stageFileStem(const MechanicalState& state) {
  std::string stem = stageName(state);
  std::replace(stem.begin(), stem.end(), '/', '_');
  return stem;
}

}  // namespace sutura
