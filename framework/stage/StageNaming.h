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
// "starts from stage 'suture', which did not converge" when an earlier stage this one starts
// from (MechanicalState::unconvergedUpstream) did not converge; "" otherwise. Pictures,
// VTU files, metrics and the summary all carry it.
std::string upstreamWarning(const MechanicalState& state);

}  // namespace sutura
