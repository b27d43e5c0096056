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
//   field data: converged (0/1), iterations, startsFromUnconverged (1 when an earlier stage
//               this one rests on or starts from did not converge). Numbers only, so that
//               VTK, ParaView and meshio all read every file; the stage and solver names and
//               the solver's message are in metrics.json, the names also in results.pvd.
// The surface file holds the skin (the `skinRegion` surface, or the whole boundary when the
// mesh has no such region) with the same point data and the cell data skinStretch (largest
// principal stretch of each triangle).
// The first stage whose rest shape is its mesh also writes that mesh (restFile, e.g.
// breast.vtu and breast_skin.vtu: zero displacement, det F 1), once per run, so that the
// run's results.pvd starts from the shape before any stage.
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
  Data<std::string> restFile{
      this, "restFile", "{stage}.vtu",
      "File for the mesh the stage rests on, when its rest shape is the mesh itself (no `rest` "
      "link); {stage} is replaced by the mesh component's name (breast.vtu, with breast_skin.vtu "
      "when surfaceFile is set); written once per run; empty: none"};
  Data<VtuEncoding> encoding{
      this, "encoding", VtuEncoding::Base64,
      "base64: compact binary inline data; ascii: readable text, every double at full precision"};

  void init() override;
  void run(RunContext& context) override;

 private:
  struct StageFields;
  bool writeFiles(const StageFields& fields, const std::string& volumeName, const std::string& surfaceName,
                  const std::string& stage, const std::string& restKind, RunContext& context) const;
};

}  // namespace sutura
