#pragma once
// Writes a triangulated surface as a scan viewer opens it: binary STL (every viewer), binary
// little-endian PLY (with one optional per-vertex scalar, e.g. a signed distance, that
// MeshLab and CloudCompare can colour by) or Wavefront OBJ (vertices and faces). Coordinates
// as given, stored as float32 (STL, PLY) or printed as the shortest decimals that read back
// to the same double (OBJ); normals (STL) from the triangles' orientation. A file is written under a
// temporary name beside it and renamed when complete: nothing half-written is left under its name on error.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "framework/base/Types.h"

namespace sutura::scan {

enum class SurfaceFormat { Stl, Ply, Obj };

// "stl", "ply", "obj" (any case); nullopt otherwise.
std::optional<SurfaceFormat> surfaceFormatNamed(const std::string& name);
// "stl", "ply", "obj": the file extension without the dot.
const char* surfaceFormatExtension(SurfaceFormat format);

struct VertexScalar {
  std::string name;            // PLY property name, e.g. "signed_distance"
  std::vector<double> values;  // one per vertex
};

// The file's bytes. `header`: STL's 80-byte header, a PLY comment, an OBJ comment line.
std::string encodeSurface(SurfaceFormat format, const std::vector<Vec3>& vertices,
                          const std::vector<std::array<int, 3>>& triangles, const std::string& header,
                          const VertexScalar* scalar = nullptr);

// Throws std::runtime_error when the file cannot be written (nothing is left under `path`
// then, nor under the temporary name).
void writeSurface(const std::string& path, SurfaceFormat format, const std::vector<Vec3>& vertices,
                  const std::vector<std::array<int, 3>>& triangles, const std::string& header = "sutura",
                  const VertexScalar* scalar = nullptr);
void writeBinaryStl(const std::string& path, const std::vector<Vec3>& vertices,
                    const std::vector<std::array<int, 3>>& triangles, const std::string& header = "sutura");

}  // namespace sutura::scan
