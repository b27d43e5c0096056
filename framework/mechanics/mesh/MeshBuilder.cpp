#include "framework/mechanics/mesh/MeshBuilder.h"

#include <algorithm>
#include <set>

#include "framework/mechanics/mesh/CurveChains.h"
#include "framework/mechanics/mesh/MeshValidation.h"
#include "framework/mechanics/mesh/SurfaceExtraction.h"

namespace sutura::mesh {

void MeshBuilder::addNode(long long id, const Vec3& x, int line) {
  auto [it, inserted] = nodeIndex_.emplace(id, static_cast<int>(nodeIds_.size()));
  if (!inserted)
    fail(line, "node " + std::to_string(id) + " is defined twice (first at line " +
                   std::to_string(nodeLines_[it->second]) + ")");
  nodeIds_.push_back(id);
  nodeX_.push_back(x);
  nodeLines_.push_back(line);
}

int MeshBuilder::region(const std::string& name, RegionKind kind, int line) {
  auto it = regionByName_.find(name);
  if (it != regionByName_.end()) {
    if (regions_[it->second].kind != kind)
      fail(line, "region name '" + name + "' is used for a " + regionKindName(regions_[it->second].kind) +
                     " and a " + regionKindName(kind) + " group; region names must be unique");
    return it->second;
  }
  regions_.push_back({name, kind});
  regionByName_[name] = static_cast<int>(regions_.size()) - 1;
  return static_cast<int>(regions_.size()) - 1;
}

int MeshBuilder::regionSet(std::vector<int> regions) {
  if (regions.empty()) return -1;
  std::sort(regions.begin(), regions.end());
  regions.erase(std::unique(regions.begin(), regions.end()), regions.end());
  auto [it, inserted] = regionSetIndex_.emplace(regions, static_cast<int>(regionSets_.size()));
  if (inserted) regionSets_.push_back(regions);
  return it->second;
}

void MeshBuilder::addTet(long long id, const std::array<long long, 4>& nodes, int line, int regionSet) {
  auto [it, inserted] = tetIndex_.emplace(id, static_cast<int>(tets_.size()));
  if (inserted) {
    tets_.push_back({id, nodes, line, regionSet});
    return;
  }
  RawTet& old = tets_[it->second];
  if (old.nodes != nodes)
    fail(line, "element " + std::to_string(id) + " is defined twice with different nodes (first at line " +
                   std::to_string(old.line) + ")");
  std::vector<int> merged;
  if (old.regionSet >= 0) merged = regionSets_[old.regionSet];
  if (regionSet >= 0)
    merged.insert(merged.end(), regionSets_[regionSet].begin(), regionSets_[regionSet].end());
  old.regionSet = this->regionSet(merged);
}

void MeshBuilder::addCell(long long id, int dim, const std::array<long long, 3>& nodes, int line,
                          int regionSet) {
  if (regionSet < 0) return;
  cells_.push_back({id, dim, nodes, line, regionSet});
}

void MeshBuilder::addNodeToRegion(long long nodeId, int region) {
  nodeMemberships_.push_back({nodeId, region});
}

int MeshBuilder::nodeIndexOf(long long id, long long element, int line) const {
  auto it = nodeIndex_.find(id);
  if (it == nodeIndex_.end())
    fail(line, "element " + std::to_string(element) + " refers to node " + std::to_string(id) +
                   ", which is not defined");
  return it->second;
}

std::vector<int> MeshBuilder::renumberNodes() const {
  // Keep the nodes of tetrahedra, in file order.
  std::vector<int> used(nodeIds_.size(), 0);
  for (const auto& t : tets_)
    for (long long id : t.nodes) used[nodeIndexOf(id, t.id, t.line)] = 1;
  std::vector<int> newIndex(nodeIds_.size(), -1);
  int count = 0;
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i]) newIndex[i] = count++;
  return newIndex;
}

TetMesh MeshBuilder::tetrahedra(const std::vector<int>& newIndex) const {
  TetMesh mesh;
  mesh.source = file_;
  mesh.points.resize(3, std::count_if(newIndex.begin(), newIndex.end(), [](int i) { return i >= 0; }));
  for (size_t i = 0; i < newIndex.size(); ++i)
    if (newIndex[i] >= 0) mesh.points.col(newIndex[i]) = nodeX_[i];
  mesh.tets.reserve(tets_.size());
  mesh.elementIds.reserve(tets_.size());
  for (const auto& t : tets_) {
    std::array<int, 4> v;
    for (int k = 0; k < 4; ++k) v[k] = newIndex[nodeIndexOf(t.nodes[k], t.id, t.line)];
    mesh.tets.push_back(v);
    mesh.elementIds.push_back(t.id);
  }
  for (int t = 0; t < mesh.tetCount(); ++t)
    if (auto problem = tetDefect(mesh, t))
      fail(tets_[t].line, "element " + std::to_string(tets_[t].id) + " (tetrahedron): " + *problem);
  return mesh;
}

std::vector<Region> MeshBuilder::regionMembers(const std::vector<int>& newIndex) const {
  std::vector<Region> regions(regions_.size());
  for (size_t r = 0; r < regions_.size(); ++r) {
    regions[r].name = regions_[r].name;
    regions[r].kind = regions_[r].kind;
  }
  for (size_t t = 0; t < tets_.size(); ++t)
    if (tets_[t].regionSet >= 0)
      for (int r : regionSets_[tets_[t].regionSet]) regions[r].tets.push_back(static_cast<int>(t));
  static const char* kCellName[] = {"vertex", "edge", "triangle"};
  for (const auto& c : cells_) {
    std::array<int, 3> v{-1, -1, -1};
    for (int k = 0; k <= c.dim; ++k) {
      v[k] = newIndex[nodeIndexOf(c.nodes[k], c.id, c.line)];
      if (v[k] < 0)
        fail(c.line, "element " + std::to_string(c.id) + " (" + kCellName[c.dim] + ") uses node " +
                         std::to_string(c.nodes[k]) +
                         ", which belongs to no tetrahedron; region elements must lie on the volume mesh");
    }
    for (int r : regionSets_[c.regionSet]) {
      Region& reg = regions[r];
      if (c.dim == 2)
        reg.triangles.push_back({v[0], v[1], v[2]});
      else if (c.dim == 1)
        reg.edges.push_back({v[0], v[1]});
      else
        reg.nodes.push_back(v[0]);
    }
  }
  for (const auto& [id, r] : nodeMemberships_) {
    auto it = nodeIndex_.find(id);
    if (it != nodeIndex_.end() && newIndex[it->second] >= 0) regions[r].nodes.push_back(newIndex[it->second]);
  }
  return regions;
}

namespace {

// Keeps the first of the elements of `list` with equal key(element), in order.
template <class List, class Key>
void dedupe(List& list, Key key) {
  std::set<decltype(key(list.front()))> seen;
  auto out = list.begin();
  for (auto& e : list)
    if (seen.insert(key(e)).second) *out++ = e;
  list.erase(out, list.end());
}

// The same element may be listed once per group it belongs to: keep one copy (tetrahedra
// sorted, triangles and edges in first-listed order whatever their orientation); curve
// edges chained head to tail.
void removeRepeatsAndChain(Region& reg) {
  if (!reg.tets.empty()) {
    std::sort(reg.tets.begin(), reg.tets.end());
    reg.tets.erase(std::unique(reg.tets.begin(), reg.tets.end()), reg.tets.end());
  }
  if (!reg.triangles.empty())
    dedupe(reg.triangles, [](std::array<int, 3> t) {
      std::sort(t.begin(), t.end());
      return t;
    });
  if (!reg.edges.empty()) {
    dedupe(reg.edges, [](std::array<int, 2> e) {
      if (e[0] > e[1]) std::swap(e[0], e[1]);
      return e;
    });
    reg.edges = orderedEdges(reg.edges);
  }
}

}  // namespace

TetMesh MeshBuilder::build(int lastLine) {
  if (tets_.empty())
    fail(lastLine, "the mesh has no tetrahedra (4-node tetrahedral elements); sutura needs a volume mesh");
  const std::vector<int> newIndex = renumberNodes();
  TetMesh mesh = tetrahedra(newIndex);
  std::vector<Region> regions = regionMembers(newIndex);
  for (Region& reg : regions) {
    removeRepeatsAndChain(reg);
    if (reg.kind == RegionKind::Points && reg.nodes.empty())
      continue;  // e.g. a tag whose nodes were all dropped
    mesh.addRegion(std::move(reg));
  }
  orientSurfaceRegionsOutward(mesh);
  return mesh;
}

}  // namespace sutura::mesh
