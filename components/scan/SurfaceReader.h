#pragma once
// Triangulated skin surfaces as 3-D surface scanners export them: STL (binary and ASCII),
// Wavefront OBJ and PLY (ASCII, binary little and big endian), chosen by the file's
// extension. Coordinates are kept in the file's own units and frame. Every problem is a
// MeshError naming the file (and the line for the text formats): an empty or truncated
// file, a number that is not one, NaN or infinite coordinates, an index out of range, no
// triangle at all. Polygons are split into fans. Vertices of STL files (stored per
// triangle) are merged where their coordinates are bit-identical.
#include <array>
#include <string>
#include <vector>

#include "framework/base/Types.h"

namespace sutura::scan {

struct TriangleSurface {
  std::string file;                           // as given to readSurface
  std::vector<Vec3> vertices;                 // file units
  std::vector<std::array<int, 3>> triangles;  // indices into vertices
};

TriangleSurface readSurface(const std::string& path);
// The same from bytes already read; `format` is "stl", "obj" or "ply".
TriangleSurface parseSurface(const std::string& bytes, const std::string& format, const std::string& file);

}  // namespace sutura::scan
