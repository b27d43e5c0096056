#pragma once
// What a scanner export may get wrong about its triangles, checked before the surface is
// trusted for ray casting: vertices repeated at one position (they split the surface along
// seams that then look like holes), triangles that collapse to a line or a point, edges
// shared by more than two triangles (non-manifold: the skin is no longer one sheet there),
// and triangles whose orientation disagrees with their neighbours'.
//
// Unambiguous faults are repaired and counted, so the caller can say so: repeated vertices
// are merged, collapsed triangles dropped, and each connected piece is oriented consistently
// (its minority flipped to agree with its majority). A non-manifold edge or a piece that
// cannot be oriented (a Möbius-like band) is a MeshError naming the file and the place, in
// the file's own coordinates.
#include <optional>
#include <string>
#include <vector>

#include "components/scan/SurfaceReader.h"

namespace sutura::scan {

struct SurfaceRepairs {
  int mergedVertices = 0;       // vertices merged into another at the same position
  int droppedTriangles = 0;     // triangles with a repeated corner after merging
  int flippedTriangles = 0;     // turned to agree with their piece's orientation
  int pieces = 0;               // connected pieces (through shared edges)
  std::string summary() const;  // one line, empty when nothing was repaired
};

SurfaceRepairs checkAndRepairSurface(TriangleSurface& surface);

// The vertices on the surface's boundary (on an edge of one triangle only), each once, in
// index order: a scan's rim, where it was cut off at the chest.
std::vector<int> boundaryVertices(const TriangleSurface& surface);

// The plane fitted by least squares to points (at least 3, not on one line): its centroid
// and unit normal (the direction of least spread; its sign is the caller's to choose), and
// the RMS distance of the points from it.
struct FittedPlane {
  Vec3 point = Vec3::Zero(), normal = Vec3::UnitZ();
  double rmsDistance = 0;
};
std::optional<FittedPlane> fitPlane(const std::vector<Vec3>& points);

}  // namespace sutura::scan
