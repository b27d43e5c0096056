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

SkinSurface skinSurface(const Component& exporter, const TetMesh& mesh, const Data<std::string>& field) {
  SkinSurface skin;
  const std::string& name = field();
  if (!name.empty() && mesh.hasRegion(name)) {
    const Region& region = mesh.region(name);
    if (region.kind != RegionKind::Surface)
      exporter.fail(field,
                    "region '" + name + "' is a " + regionKindName(region.kind) + " region, not a surface");
    skin.triangles = region.triangles;
    skin.isRegion = true;
    return skin;
  }
  if (field.isSet() && !name.empty()) {
    std::string known;
    for (const auto& [n, r] : mesh.regions)
      if (r.kind == RegionKind::Surface) known += (known.empty() ? "" : ", ") + n;
    exporter.fail(field, "the mesh has no region '" + name +
                             "' (surface regions: " + (known.empty() ? "none" : known) + ")");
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
