#pragma once
// One name per solved stage, shared by exporters (file names, titles), metrics.json and the
// regression references, so that all of them speak of the same "suture" or "gravity".
#include <string>

namespace sutura {

class MechanicalState;

// The path of the state's node without the leading '/' ("suture", "model/gravity"); the
// state's own name when it sits in the root node.
std::string stageName(const MechanicalState& state);
// The stage name made safe for a file name: '/' becomes '_'.
std::string stageFileStem(const MechanicalState& state);

}  // namespace sutura
