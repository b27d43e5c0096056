#include "components/forcefields/ForceFieldRegions.h"

#include <cmath>
#include <sstream>

#include "framework/core/Error.h"

namespace sutura {

namespace {

const char* kindWord(RegionKind kind) { return regionKindName(kind); }

std::string knownRegions(const TetMesh& mesh) {
  if (mesh.regions.empty()) return "the mesh has no named regions";
  std::ostringstream s;
  s << "known regions: ";
  bool first = true;
  for (const auto& [name, region] : mesh.regions) {
    s << (first ? "" : ", ") << "'" << name << "' (" << kindWord(region.kind) << ")";
    first = false;
  }
  return s.str();
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

const Region& requireRegion(const TetMesh& mesh, const std::string& name, RegionKind kind,
                            const std::string& component, const std::string& field) {
  auto it = mesh.regions.find(name);
  if (it == mesh.regions.end()) throw InputError(unknownRegionText(mesh, name), {}, component, field);
  if (it->second.kind != kind)
    throw InputError("region '" + name + "' is a " + kindWord(it->second.kind) + " region, a " +
                         kindWord(kind) + " region is needed; " + knownRegions(mesh),
                     {}, component, field);
  return it->second;
}

std::vector<int> selectTetrahedra(const TetMesh& mesh, const std::string& name,
                                  const std::string& component) {
  std::vector<int> tets;
  if (name.empty()) {
    tets.resize(mesh.tets.size());
    for (size_t t = 0; t < tets.size(); ++t) tets[t] = static_cast<int>(t);
  } else {
    tets = requireRegion(mesh, name, RegionKind::Volume, component).tets;
    if (tets.empty())
      throw InputError("volume region '" + name + "' has no tetrahedra", {}, component, "region");
  }
  for (int t : tets)
    if (t < 0 || t >= mesh.tetCount())
      throw MeshError("tetrahedron index " + std::to_string(t) + " out of range (the mesh has " +
                          std::to_string(mesh.tetCount()) + ")",
                      {}, component, "region");
  return tets;
}

std::vector<std::array<int, 3>> selectTriangles(const TetMesh& mesh, const std::string& name,
                                                const std::string& component) {
  if (name.empty())
    throw InputError("a surface region is required; " + knownRegions(mesh), {}, component, "region");
  const Region& region = requireRegion(mesh, name, RegionKind::Surface, component);
  if (region.triangles.empty())
    throw InputError("surface region '" + name + "' has no triangles", {}, component, "region");
  for (const auto& tri : region.triangles)
    for (int n : tri)
      if (n < 0 || n >= mesh.nodeCount())
        throw MeshError("surface region '" + name + "' refers to node " + std::to_string(n) +
                            " (the mesh has " + std::to_string(mesh.nodeCount()) + " nodes)",
                        {}, component, "region");
  return region.triangles;
}

void requireFinite(double value, const std::string& component, const std::string& field) {
  if (!std::isfinite(value))
    throw InputError("must be a finite number, got " + number(value), {}, component, field);
}

void requirePositive(double value, const std::string& component, const std::string& field) {
  if (!(std::isfinite(value) && value > 0))
    throw InputError("must be > 0, got " + number(value), {}, component, field);
}

void requireNonNegative(double value, const std::string& component, const std::string& field) {
  if (!(std::isfinite(value) && value >= 0))
    throw InputError("must be >= 0, got " + number(value), {}, component, field);
}

}  // namespace sutura
