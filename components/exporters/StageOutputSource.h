#pragma once
// Optional interface of a mesh provider that writes files of its own for every solved stage
// on its mesh, e.g. a scanned breast's skin in the scan's frame and unit. VtuExporter calls
// it after the stage's VTU files, so that a scene which replaces its mesh provider gets those
// outputs without another element. The exporter knows nothing of what the files are.
#include "framework/core/RunContext.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {

class StageOutputSource {
 public:
  virtual ~StageOutputSource() = default;
  // Writes (and records in `context`) the provider's files for the solved stage `state`.
  // Throws InputError (through the provider's fail()) when a file cannot be written.
  virtual void writeStageOutputs(const MechanicalState& state, RunContext& context) const = 0;
};

}  // namespace sutura
