#include "components/constraints/ConstraintMapping.h"

#include "components/loaders/LinkedMesh.h"

namespace sutura {

const TetMesh& ConstraintMapping::linkedMesh() const { return sutura::linkedMesh(*this, mesh); }

void ConstraintMapping::begin(ConstraintSet& set, const TetMesh& rest) const {
  requireSameTopology(*this, mesh, rest);
  set.setPrecedence(label(), priority());
}

const Region& ConstraintMapping::findRegion(const TetMesh& m, const std::string& name,
                                            const std::string& field, std::vector<RegionKind> kinds) const {
  auto known = [&] {
    std::string s;
    for (const auto& [n, r] : m.regions)
      s += (s.empty() ? "" : ", ") + ("'" + n + "' (") + regionKindName(r.kind) + ")";
    return s.empty() ? std::string("the mesh has no regions") : "known regions: " + s;
  };
  auto it = m.regions.find(name);
  if (it == m.regions.end()) fail(field, unknownRegionText(m, name));
  if (!kinds.empty()) {
    bool ok = false;
    std::string wanted;
    for (RegionKind k : kinds) {
      ok = ok || it->second.kind == k;
      wanted += (wanted.empty() ? "" : " or ") + std::string(regionKindName(k));
    }
    if (!ok)
      fail(field, "region '" + name + "' is a " + regionKindName(it->second.kind) + " region; a " + wanted +
                      " region is needed; " + known());
  }
  if (it->second.nodes.empty()) fail(field, "region '" + name + "' has no nodes");
  return it->second;
}

void ConstraintMapping::rethrowAsOwn(const InputError& e, const std::string& field) const {
  const std::string f = e.field().empty() ? field : e.field();
  SourceLocation where = location();
  if (BaseData* d = findField(f); d && !d->givenAt().text().empty()) where = d->givenAt();
  if (dynamic_cast<const MeshError*>(&e)) throw MeshError(e.message(), where, label(), f);
  throw InputError(e.message(), where, label(), f);
}

}  // namespace sutura
