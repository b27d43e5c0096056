#pragma once
// Checks of a mesh's named regions against its volume, for meshes a user brings: a surface
// region that should be part of the boundary but holds faces inside the body (an energy on
// a membrane in the tissue), nodes that sit at the same place (a surface split silently),
// regions that name nothing, curves that are not chains, the boundary not covered by the
// named surfaces. `sutura check` prints describeRegions(); energies and constraints on
// boundary surfaces call requireBoundarySurface().
#include <string>
#include <vector>

#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

// Triangles of a surface region that are not faces of exactly one tetrahedron.
struct InteriorFaces {
  int count = 0;   // interior triangles (faces of two tetrahedra, or of none)
  int inside = 0;  // of them, faces between two tetrahedra
  int first = -1;  // index in region.triangles of the first one, -1 when none
  Vec3 firstCentroid = Vec3::Zero();
};
InteriorFaces interiorFaces(const TetMesh& mesh, const Region& surface);

// Throws InputError (component, field) when the surface region `name` holds triangles
// that are not on the boundary of the volume mesh, naming the region, how many, and the
// first one with its nodes and position; `allowField` names the field that allows
// interior faces (said in the message). Regions of other kinds are not checked.
void requireBoundarySurface(const TetMesh& mesh, const std::string& name, const std::string& component,
                            const std::string& field, const std::string& allowField);

// Distinct nodes at the same position (closer than `relativeTolerance` times the diagonal
// of the mesh's bounding box).
struct DuplicateNodes {
  int count = 0;  // nodes that coincide with an earlier node
  int firstA = -1, firstB = -1;
};
DuplicateNodes duplicateNodes(const TetMesh& mesh, double relativeTolerance = 1e-9);

// The connected chains of a curve region and the surface regions that hold every edge
// of it (as an edge of one of their triangles).
struct CurveShape {
  int chains = 0;
  int closedChains = 0;
  bool simple = true;  // false when a node has three or more edges (branches)
  std::vector<std::string> onSurfaces;
};
CurveShape curveShape(const TetMesh& mesh, const Region& curve);

// Largest distance of the region's nodes from the plane n·x = offset (n unit), m.
double largestPlaneDistance(const TetMesh& mesh, const Region& region, const Vec3& unitNormal, double offset);

// The region report, one line each: per region kind, element count, area / length, for
// surfaces how many triangles lie on the boundary (and how many were turned to face
// outward), for curves the chains and the surfaces they lie on; then duplicate nodes,
// empty regions and the boundary faces that no surface region names. Problems start with
// "warning:", the rest is information.
std::vector<std::string> describeRegions(const TetMesh& mesh);

// The same problems as describeRegions() (duplicate nodes, empty regions, surfaces with
// faces inside the body, curves that branch), one message each, for the loaders' warnings.
std::vector<std::string> regionWarnings(const TetMesh& mesh);

}  // namespace sutura::mesh
