#pragma once
// What the exporters share: the solved state they read, the skin surface they draw, and
// writing a text file into the run's output folder.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/stage/MechanicalState.h"
#include "framework/stage/StageOrder.h"

namespace sutura {

class Component;

// The state behind `link`, solved; fails (naming the component and field) when it was not.
const MechanicalState& solvedState(const Component& exporter, const Link<MechanicalState>& link);

// What an exporter says when its state comes later in the scene (framework/stage/StageOrder.h).
inline constexpr const char* kExporterAfterState = "when this exporter runs: the exporter must come after it";

// The rest mesh of `state` once it is initialized (a linked state is, before the exporter),
// else nullptr: exporters check the regions they name at init, before anything is solved,
// so that a misspelt region does not end a long run after its solve.
const TetMesh* meshAtInit(const MechanicalState* state);

// The region `name` of `kind`; fails on `field` when the mesh has no region of that name
// (naming the regions of that kind it has) or has one of another kind.
const Region& requireRegion(const Component& owner, const TetMesh& mesh, const BaseData& field,
                            const std::string& name, RegionKind kind);

// The triangles of the Surface region `name` when the mesh has it; else, when `explicitly`
// is false, the whole boundary surface (and `found` is false); an explicitly named region
// that is missing or not a surface fails on `field`.
struct SkinSurface {
  std::vector<std::array<int, 3>> triangles;
  bool isRegion = false;  // false: the boundary surface stands in for a missing region
};
SkinSurface skinSurface(const Component& exporter, const TetMesh& mesh, const Data<std::string>& field);

// Writes `text` to `path`; InputError naming the path when it cannot.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

// "suture" -> "suture.vtu" style names: `pattern` with every "{stage}" replaced.
std::string expandStagePattern(const std::string& pattern, const std::string& stageStem);

}  // namespace sutura
