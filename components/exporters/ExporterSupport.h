#pragma once
// What the exporters share: the solved state they read, the skin surface they draw, and
// writing a text file into the run's output folder.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/stage/MechanicalState.h"

namespace sutura {

class Component;

// The state behind `link`, solved; fails (naming the component and field) when it was not.
const MechanicalState& solvedState(const Component& exporter, const Link<MechanicalState>& link);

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
