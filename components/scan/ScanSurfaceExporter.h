#pragma once
// <ScanSurfaceExporter>: the predicted skin after a stage as a binary STL in the scan's own
// frame and unit (ScannedBreast's), so that it opens over the original scan in the viewer
// the scan came from.
//
//   <ScanSurfaceExporter state="@/gravity/state" scan="@/breast"/>   writes gravity_skin_scan.stl
//
// The first stage whose rest shape is the mesh itself also writes that mesh's skin once
// (breast_skin_scan.stl: the model before surgery, to check it against the scan).
#include "components/scan/ScannedBreast.h"
#include "framework/core/Component.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {

class ScanSurfaceExporter : public Component {
 public:
  RequiredLink<MechanicalState> stateLink{this, "state", "Solved stage to write, e.g. @/gravity/state"};
  RequiredLink<ScannedBreast> scanLink{this, "scan",
                                       "The ScannedBreast whose frame and unit to write in, e.g. @/breast"};
  Data<std::string> file{this, "file", "{stage}_skin_scan.stl",
                         "File name in the output folder; {stage} is replaced by the stage name", NonEmpty()};
  Data<std::string> restFile{
      this, "restFile", "{stage}_skin_scan.stl",
      "File for the skin of the mesh the stage rests on, when that is the mesh itself; "
      "{stage} is replaced by the mesh component's name; written once per run; empty: none"};
  Data<std::string> skinRegion{this, "skinRegion", "skin", "Surface region written as the skin"};

  void run(RunContext& context) override;
};

}  // namespace sutura
