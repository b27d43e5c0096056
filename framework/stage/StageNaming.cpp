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

std::string upstreamWarning(const MechanicalState& state) {
  const auto up = state.unconvergedUpstream();
  if (up.empty()) return {};
  std::string names;
  for (const MechanicalState* s : up) names += (names.empty() ? "'" : ", '") + stageName(*s) + "'";
  return "starts from stage" + std::string(up.size() > 1 ? "s " : " ") + names + ", which did not converge";
}

}  // namespace sutura
