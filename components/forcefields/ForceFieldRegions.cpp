#include "components/forcefields/ForceFieldRegions.h"

#include <cmath>
#include <sstream>

#include "framework/base/Error.h"
#include "framework/mechanics/mesh/RegionChecks.h"

namespace sutura {

namespace {

std::string knownRegions(const TetMesh& mesh) {
  if (mesh.regions.empty()) return "the mesh has no named regions";
  std::ostringstream s;
  s << "known regions: ";
  bool first = true;
  for (const auto& [name, region] : mesh.regions) {
    s << (first ? "" : ", ") << "'" << name << "' (" << regionKindName(region.kind) << ")";
    first = false;
  }
  return s.str();
}

// A MeshError of `owner`, located like Component::fail (the field's line when it was given).
[[noreturn]] void failMesh(const Component& owner, const std::string& field, const std::string& message) {
  SourceLocation where = owner.location();
  if (!field.empty())
    if (BaseData* f = owner.findField(field); f && !f->givenAt().text().empty()) where = f->givenAt();
  throw MeshError(message, where, owner.label(), field);
}

const Region& requireRegion(const Component& owner, const TetMesh& mesh, const Data<std::string>& region,
                            RegionKind kind) {
  auto it = mesh.regions.find(region());
  if (it == mesh.regions.end()) owner.fail(region, unknownRegionText(mesh, region()));
  if (it->second.kind != kind)
    owner.fail(region, "region '" + region() + "' is a " + regionKindName(it->second.kind) + " region, a " +
                           regionKindName(kind) + " region is needed; " + knownRegions(mesh));
  return it->second;
}

}  // namespace

std::vector<int> selectTetrahedra(const Component& owner, const TetMesh& mesh,
                                  const Data<std::string>& region) {
  std::vector<int> tets;
  if (region().empty()) {
    tets.resize(mesh.tets.size());
    for (size_t t = 0; t < tets.size(); ++t) tets[t] = static_cast<int>(t);
  } else {
    tets = requireRegion(owner, mesh, region, RegionKind::Volume).tets;
    if (tets.empty()) owner.fail(region, "volume region '" + region() + "' has no tetrahedra");
  }
  for (int t : tets)
    if (t < 0 || t >= mesh.tetCount())
      failMesh(owner, region.name(),
               "tetrahedron index " + std::to_string(t) + " out of range (the mesh has " +
                   std::to_string(mesh.tetCount()) + ")");
  return tets;
}

std::vector<std::array<int, 3>> selectTriangles(const Component& owner, const TetMesh& mesh,
                                                const Data<std::string>& region) {
  if (region().empty()) owner.fail(region, "a surface region is required; " + knownRegions(mesh));
  const Region& r = requireRegion(owner, mesh, region, RegionKind::Surface);
  if (r.triangles.empty()) owner.fail(region, "surface region '" + region() + "' has no triangles");
  for (const auto& tri : r.triangles)
    for (int n : tri)
      if (n < 0 || n >= mesh.nodeCount())
        failMesh(owner, region.name(),
                 "surface region '" + region() + "' refers to node " + std::to_string(n) + " (the mesh has " +
                     std::to_string(mesh.nodeCount()) + " nodes)");
  return r.triangles;
}

void requirePositiveVolumes(const Component& owner, const TetMesh& rest, const std::vector<int>& tets) {
  for (int t : tets) {
    const auto& tet = rest.tets[t];
    for (int n : tet)
      if (n < 0 || n >= rest.nodeCount())
        failMesh(owner, "",
                 "tetrahedron " + std::to_string(t) + " refers to node " + std::to_string(n) +
                     " (the mesh has " + std::to_string(rest.nodeCount()) + " nodes)");
    Mat3 dm;
    for (int k = 0; k < 3; ++k) dm.col(k) = rest.points.col(tet[k + 1]) - rest.points.col(tet[0]);
    const double volume = dm.determinant() / 6.0;
    if (!(volume > 0) || !std::isfinite(volume)) {
      std::ostringstream s;
      s << "tetrahedron " << t << " has non-positive rest volume " << volume
        << " m^3 (inverted or degenerate)";
      failMesh(owner, "", s.str());
    }
  }
}

void requirePositiveAreas(const Component& owner, const TetMesh& rest,
                          const std::vector<std::array<int, 3>>& triangles, const Data<std::string>& region) {
  for (std::size_t e = 0; e < triangles.size(); ++e) {
    const auto& tri = triangles[e];
    const Vec3 e1 = rest.points.col(tri[1]) - rest.points.col(tri[0]);
    const Vec3 e2 = rest.points.col(tri[2]) - rest.points.col(tri[0]);
    const double twiceArea = e1.cross(e2).norm();
    // Relative test: a sliver whose area is round-off of its edge lengths is degenerate.
    if (!(twiceArea > 1e-14 * (e1.squaredNorm() + e2.squaredNorm())) || !std::isfinite(twiceArea)) {
      std::ostringstream s;
      s << "triangle " << e << " of region '" << region() << "' (nodes " << tri[0] << ", " << tri[1] << ", "
        << tri[2] << ") has zero rest area";
      failMesh(owner, region.name(), s.str());
    }
  }
}

void requireBoundaryTriangles(const Component& owner, const TetMesh& mesh, const Data<std::string>& region,
                              const Data<bool>& allowInterior) {
  if (allowInterior()) return;
  try {
    mesh::requireBoundarySurface(mesh, region(), owner.label(), region.name(), allowInterior.name());
  } catch (const InputError& e) {
    owner.fail(region, e.message());
  }
}

}  // namespace sutura
