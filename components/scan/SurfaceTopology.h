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
#include <string>

#include "components/scan/SurfaceReader.h"

namespace sutura::scan {

struct SurfaceRepairs {
  int mergedVertices = 0;     // vertices merged into another at the same position
  int droppedTriangles = 0;   // triangles with a repeated corner after merging
  int flippedTriangles = 0;   // turned to agree with their piece's orientation
  int pieces = 0;             // connected pieces (through shared edges)
  std::string summary() const;  // one line, empty when nothing was repaired
};

SurfaceRepairs checkAndRepairSurface(TriangleSurface& surface);

}  // namespace sutura::scan
