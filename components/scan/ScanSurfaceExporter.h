#pragma once
// <ScanSurfaceExporter>: the predicted skin after a stage in the scan's own frame and unit
// (ScannedBreast's), as STL, PLY and/or OBJ, so that it opens over the original scan in the
// viewer the scan came from.
//
//   <ScanSurfaceExporter state="@/gravity/state" scan="@/breast"/>   writes gravity_skin_scan.stl
//   <ScanSurfaceExporter state="@/gravity/state" scan="@/breast" format="stl ply obj"/>
//                                      writes gravity_skin_scan.stl, .ply and .obj
//
// The file holds the skin's nodes only (renumbered from 0 in the mesh's node order) and its
// triangles, outward. The PLY also carries each vertex's signed distance to the scan
// (`signed_distance_to_scan`, in the scan's unit, + outside the pre-operative skin: the
// ScannedBreast's signedDistanceToScan) for a viewer to colour by. Each file is written under
// a temporary name and renamed when complete.
//
// The first stage whose rest shape is the mesh itself also writes that mesh's skin once
// (breast_skin_scan.stl: the model before surgery, to check it against the scan).
#include <vector>

#include "components/scan/ScannedBreast.h"
#include "components/scan/SurfaceWriter.h"
#include "framework/core/Component.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {

// Writes the skin (`skinTriangles`, outward) of the solved stage `state` in `breast`'s scan frame and unit,
// in each of `formats`, as `filePattern` ({stage}: the stage's file stem; the extension replaced by each
// format's), and, when the stage rests on the mesh itself, the mesh's skin once as
// `restPattern` ({stage}: the mesh component's name; empty: not). A file already written in
// this run is not written again. Errors are InputErrors of `owner`.
void writeScanSkinFiles(const Component& owner, const std::vector<scan::SurfaceFormat>& formats,
                        const ScannedBreast& breast, const MechanicalState& state,
                        const std::vector<std::array<int, 3>>& skinTriangles, const std::string& filePattern,
                        const std::string& restPattern, RunContext& context);

class ScanSurfaceExporter : public Component {
 public:
  RequiredLink<MechanicalState> stateLink{this, "state", "Solved stage to write, e.g. @/gravity/state"};
  RequiredLink<ScannedBreast> scanLink{this, "scan",
                                       "The ScannedBreast whose frame and unit to write in, e.g. @/breast"};
  Data<std::string> file{
      this, "file", "{stage}_skin_scan.stl",
      "File name in the output folder; {stage} is replaced by the stage name; its extension "
      "(.stl, .ply, .obj) is replaced by each format's",
      NonEmpty()};
  Data<std::string> restFile{
      this, "restFile", "{stage}_skin_scan.stl",
      "File for the skin of the mesh the stage rests on, when that is the mesh itself; "
      "{stage} is replaced by the mesh component's name; written once per run; empty: none"};
  Data<std::vector<std::string>> format{
      this, "format", std::vector<std::string>{},
      "Formats to write, any of stl (binary), ply (binary, with the signed distance to the scan per "
      "vertex), obj; empty: the one of the file name's extension"};
  Data<std::string> skinRegion{this, "skinRegion", "skin", "Surface region written as the skin"};

  void init() override;
  void run(RunContext& context) override;

 private:
  std::vector<scan::SurfaceFormat> formats_;
};

}  // namespace sutura
