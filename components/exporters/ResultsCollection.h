#pragma once
// results.pvd: the run as one ParaView time series, the rest mesh first (timestep 0) and
// then every stage's volume file in the order the stages ran (timesteps 1, 2, ...), each
// entry named after its stage; results_skin.pvd the same for the skin surfaces. Points are
// each stage's rest shape: "Warp By Vector" on `displacement` shows the solved shapes.
// Nothing is written when the run wrote no VTU file.
#include "framework/core/RunContext.h"

namespace sutura {

inline constexpr const char* kResultsCollection = "results.pvd";
inline constexpr const char* kSkinCollection = "results_skin.pvd";

void writeResultsCollections(RunContext& context);

}  // namespace sutura
