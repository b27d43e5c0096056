#pragma once
// <VtuExporter>: a solved stage as VTK XML files for ParaView.
//
//   <VtuExporter state="@/gravity/state"/>   writes gravity.vtu and gravity_skin.vtu
//
// The volume file holds the stage's rest mesh (points = rest positions, so that ParaView's
// "Warp By Vector" on `displacement` shows the solved shape) with
//   point data: displacement, position (solved), one 0/1 array "region:NAME" per node,
//               surface, curve and point region;
//   cell data:  detF, energyDensity (J/m^3 of rest volume), infeasible (1 where det F <= 0
//               or the energy is not finite: those values are written as 0), one 0/1 array
//               "region:NAME" per volume region;
//   field data: converged (0/1), stage, solver, iterations; when not converged also
//               NotConverged (the solver's reason), whatever the file name.
// The surface file holds the skin (the `skinRegion` surface, or the whole boundary when the
// mesh has no such region) with the same point data and the cell data skinStretch (largest
// principal stretch of each triangle).
#include "framework/core/Component.h"
#include "framework/io/VtuWriter.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {

class VtuExporter : public Component {
 public:
  RequiredLink<MechanicalState> stateLink{this, "state", "Solved stage to write, e.g. @/gravity/state"};
  Data<std::string> file{this, "file", "{stage}.vtu",
                         "Volume file name in the output folder; {stage} is replaced by the stage name",
                         NonEmpty()};
  Data<std::string> surfaceFile{
      this, "surfaceFile", "{stage}_skin.vtu",
      "Skin surface file name in the output folder (empty: none); {stage} as in file"};
  Data<std::string> skinRegion{
      this, "skinRegion", "skin",
      "Surface region written as the skin (default 'skin'; when the mesh has no region "
      "of that name and the field was not set, the boundary surface)"};
  Data<VtuEncoding> encoding{
      this, "encoding", VtuEncoding::Base64,
      "base64: compact binary inline data; ascii: readable text, every double at full precision"};

  void run(RunContext& context) override;
};

}  // namespace sutura
