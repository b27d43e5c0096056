#include "components/exporters/ExporterSupport.h"

#include <fstream>

#include "framework/core/Component.h"

namespace sutura {

const MechanicalState& solvedState(const Component& exporter, const Link<MechanicalState>& link) {
  const MechanicalState* state = link.get();
  if (!state) exporter.fail(link, "no state linked");
  if (!state->solved())
    exporter.fail(link, "state " + state->path() +
                            " has not been solved: the exporter must come after it in the scene");
  return *state;
}

const TetMesh* meshAtInit(const MechanicalState* state) {
  if (!state || state->state() != ComponentState::Initialized) return nullptr;
  return &state->mesh();
}

const Region& requireRegion(const Component& owner, const TetMesh& mesh, const BaseData& field,
                            const std::string& name, RegionKind kind) {
  if (!mesh.hasRegion(name)) {
    std::string known;
    for (const auto& [n, r] : mesh.regions)
      if (r.kind == kind) known += (known.empty() ? "" : ", ") + n;
    owner.fail(field, "the mesh has no region '" + name + "' (" + regionKindName(kind) +
                          " regions: " + (known.empty() ? "none" : known) + ")");
  }
  const Region& region = mesh.region(name);
  if (region.kind != kind)
    owner.fail(field, "region '" + name + "' is a " + regionKindName(region.kind) + " region, not a " +
                          regionKindName(kind) + " region");
  return region;
}

SkinSurface skinSurface(const Component& exporter, const TetMesh& mesh, const Data<std::string>& field) {
  SkinSurface skin;
  const std::string& name = field();
  if (!name.empty() && (field.isSet() || mesh.hasRegion(name))) {
    skin.triangles = requireRegion(exporter, mesh, field, name, RegionKind::Surface).triangles;
    skin.isRegion = true;
    return skin;
  }
  skin.triangles = mesh.boundaryTriangles();
  return skin;
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw InputError("cannot write " + path.string());
}

std::string expandStagePattern(const std::string& pattern, const std::string& stageStem) {
  std::string result = pattern;
  const std::string key = "{stage}";
  for (std::size_t at = result.find(key); at != std::string::npos;
       at = result.find(key, at + stageStem.size()))
    result.replace(at, key.size(), stageStem);
  return result;
}

}  // namespace sutura
