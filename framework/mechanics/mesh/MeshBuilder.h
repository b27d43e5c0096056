#pragma once
// Collects what a file reader finds (nodes and elements by their file ids, with the line
// they came from, and the named regions they belong to) and turns it into a checked
// TetMesh: ids mapped to indices, nodes used by no tetrahedron dropped, every tetrahedron
// checked (errors name file:line and the element id), surface regions oriented outward,
// curve regions chained.
#include <array>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "framework/base/Error.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

class MeshBuilder {
 public:
  explicit MeshBuilder(std::string file) : file_(std::move(file)) {}

  // A duplicate id is an error naming both lines.
  void addNode(long long id, const Vec3& x, int line);
  // Index of a region, created on first use. The same name with another kind is an error at `line`.
  int region(const std::string& name, RegionKind kind, int line);
  // Index of a set of regions (interned: elements share it).
  int regionSet(std::vector<int> regions);
  // A tetrahedron in the regions of `regionSet` (-1: none). The same id twice is the same
  // element listed in several groups (MSH 2.2 does that) when the nodes agree, else an error.
  void addTet(long long id, const std::array<long long, 4>& nodes, int line, int regionSet);
  // A vertex (dim 0), edge (1) or triangle (2) of the given regions; its nodes must be
  // nodes of tetrahedra.
  void addCell(long long id, int dim, const std::array<long long, 3>& nodes, int line, int regionSet);
  // Node-set membership by node id (point data tags). Nodes of no tetrahedron are skipped.
  void addNodeToRegion(long long nodeId, int region);

  size_t tetCount() const { return tets_.size(); }
  // `lastLine`: where to point "no tetrahedra" errors (end of the file).
  TetMesh build(int lastLine);

 private:
  struct RawTet {
    long long id;
    std::array<long long, 4> nodes;
    int line;
    int regionSet;
  };
  struct RawCell {
    long long id;
    int dim;
    std::array<long long, 3> nodes;
    int line;
    int regionSet;
  };
  struct RegionInfo {
    std::string name;
    RegionKind kind;
  };
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw MeshError(message, {file_, line});
  }
  // The steps of build(), in order.
  // Index of node `id` in nodeX_ (an error at `line` of `element` when undefined).
  int nodeIndexOf(long long id, long long element, int line) const;
  // Per node of the file (nodeX_ order): its index in the mesh, -1 when no tetrahedron
  // uses it (the kept nodes stay in file order).
  std::vector<int> renumberNodes() const;
  // Points and tetrahedra, every tetrahedron checked (an error at its line).
  TetMesh tetrahedra(const std::vector<int>& newIndex) const;
  // Every region with its tetrahedra, cells and tagged nodes as listed (repeats kept).
  std::vector<Region> regionMembers(const std::vector<int>& newIndex) const;

  std::string file_;
  std::vector<long long> nodeIds_;
  std::vector<Vec3> nodeX_;
  std::vector<int> nodeLines_;
  std::unordered_map<long long, int> nodeIndex_;
  std::vector<RawTet> tets_;
  std::unordered_map<long long, int> tetIndex_;
  std::vector<RawCell> cells_;
  std::vector<RegionInfo> regions_;
  std::map<std::string, int> regionByName_;
  std::vector<std::vector<int>> regionSets_;
  std::map<std::vector<int>, int> regionSetIndex_;
  std::vector<std::pair<long long, int>> nodeMemberships_;
};

}  // namespace sutura::mesh
