#pragma once
// What a scanner export may get wrong about its triangles, checked before the surface is
// trusted for ray casting: vertices repeated at one position (they split the surface along
// seams that then look like holes), triangles that collapse to a line or a point, edges
// shared by more than two triangles (non-manifold: the skin is no longer one sheet there),
// and triangles whose orientation disagrees with their neighbours'.
//
// Unambiguous faults are repaired and counted, so the caller can say so: vertices closer than
// kMergeTolerance of the surface's size (its bounding box diagonal) are merged, collapsed triangles dropped,
// and each connected piece is oriented consistently (its minority flipped to agree with its majority). A
// non-manifold edge or a piece that cannot be oriented (a Möbius-like band) is a MeshError naming the file
// and the place, in the file's own coordinates.
#include <optional>
#include <string>
#include <vector>

#include "components/scan/SurfaceReader.h"

namespace sutura::scan {

// Vertices closer than this fraction of the surface's bounding-box diagonal are one vertex
// (0.003 mm on a 25 cm scan): repeated vertices, bit-identical or rounded differently (a seam
// between scanner patches, coordinates written with fewer digits), far below any triangle a
// scanner makes.
inline constexpr double kMergeTolerance = 1e-5;

struct SurfaceRepairs {
  int mergedVertices = 0;       // vertices merged into another within mergeTolerance
  double mergeTolerance = 0;    // file units
  int droppedTriangles = 0;     // triangles with a repeated corner after merging
  int flippedTriangles = 0;     // turned to agree with their piece's orientation
  int pieces = 0;               // connected pieces (through shared edges)
  std::string summary() const;  // one line, empty when nothing was repaired
};

SurfaceRepairs checkAndRepairSurface(TriangleSurface& surface);

// The vertices on the surface's boundary (on an edge of one triangle only), each once, in
// index order: a scan's rim, where it was cut off at the chest.
std::vector<int> boundaryVertices(const TriangleSurface& surface);

// The boundary of the triangle sheet as closed loops (after checkAndRepairSurface: one sheet,
// consistently oriented): each loop's vertices in order along its edges (the direction of
// their triangles), and its length (file units). Where two fans of triangles touch at a
// vertex, each loop follows its own fan. A scan cut off at the chest has one loop, its rim;
// every other loop is a hole (or the edge of a separate piece).
struct BoundaryLoop {
  std::vector<int> vertices;
  double length = 0;
};
std::vector<BoundaryLoop> boundaryLoops(const TriangleSurface& surface);

// The plane fitted by least squares to points (at least 3, not on one line): its centroid
// and unit normal (the direction of least spread; its sign is the caller's to choose), and
// the RMS distance of the points from it.
struct FittedPlane {
  Vec3 point = Vec3::Zero(), normal = Vec3::UnitZ();
  double rmsDistance = 0;
};
std::optional<FittedPlane> fitPlane(const std::vector<Vec3>& points);

}  // namespace sutura::scan
