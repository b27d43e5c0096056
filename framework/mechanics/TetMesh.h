#pragma once
// A tetrahedral mesh with named regions. Pure data plus geometric queries: loaders and
// generators produce it, energy terms and constraints read it.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "framework/base/Types.h"

namespace sutura {

enum class RegionKind { Volume, Surface, Curve, Points };

const char* regionKindName(RegionKind kind);
struct TetMesh;
// Volume enclosed by the tetrahedra of `rest` at positions x (3N, node-major), m³.
double deformedVolume(const TetMesh& rest, const Vector& x);
// The region kind of a mesh-file entity of dimension 0 (points) .. 3 (volume).
RegionKind regionKindOfDimension(int dimension);

struct Region {
  std::string name;
  RegionKind kind = RegionKind::Points;
  std::vector<int> tets;  // Volume: tetrahedron indices
  std::vector<std::array<int, 3>>
      triangles;                          // Surface: node triples (outward orientation when on the boundary)
  std::vector<std::array<int, 2>> edges;  // Curve: node pairs, in chain order when the curve is a chain
  std::vector<int> nodes;                 // every region: its nodes, sorted, unique
  // Surface: how many boundary triangles the file listed facing inward (turned outward by
  // orientSurfaceRegionsOutward); reported by `sutura check`.
  int flippedTriangles = 0;
};

struct MeshQuality {
  double minDihedralDegrees = 0, maxDihedralDegrees = 0;
  double minVolume = 0;       // m^3
  double maxAspectRatio = 0;  // circumradius / (3 * inradius): 1 for a regular tetrahedron
  int worstAspectTet = -1;
  // The tetrahedra where the other extremes occur (-1 when there is none).
  int minVolumeTet = -1, minDihedralTet = -1, maxDihedralTet = -1;
  int tetCount = 0;
};

class TetMesh {
 public:
  Eigen::Matrix3Xd points;               // rest positions, m
  std::vector<std::array<int, 4>> tets;  // positively oriented: det[p1-p0, p2-p0, p3-p0] > 0
  std::map<std::string, Region> regions;
  // Optional provenance, filled by file readers (empty when generated): the file's element
  // id of each tetrahedron, so that later errors can name the element the user knows.
  std::vector<long long> elementIds;
  std::string source;  // file the mesh was read from

  int nodeCount() const { return static_cast<int>(points.cols()); }
  int tetCount() const { return static_cast<int>(tets.size()); }
  // Rest positions flattened node-major (see Types.h).
  Vector positions() const;

  bool hasRegion(const std::string& name) const { return regions.count(name) != 0; }
  // Throws MeshError naming the region and listing the known ones.
  const Region& region(const std::string& name) const;
  // Adds or replaces a region; fills `nodes` from its elements when left empty.
  void addRegion(Region region);

  // Boundary triangles (faces of exactly one tetrahedron), outward oriented.
  std::vector<std::array<int, 3>> boundaryTriangles() const;
  double tetVolume(int t) const;
  double totalVolume() const;
  MeshQuality quality() const;
  // Throws MeshError naming the first tetrahedron with non-positive volume (after
  // orientation is fixed) or an index out of range.
  void validate() const;
  // "tetrahedron 12" or "element 57 (tetrahedron 12) of mesh.msh" when provenance is known.
  std::string describeTet(int t) const;
};

// One paragraph for reports (`sutura check`): counts, volume, the quality figures with the
// tetrahedra where they occur, and the regions with their kinds and sizes.
std::string describeMesh(const TetMesh& mesh, const MeshQuality& quality);
// "no region 'bak' in the mesh (did you mean back?)": the closest names; every name only
// when none is close.
std::string unknownRegionText(const TetMesh& mesh, const std::string& name);

}  // namespace sutura
