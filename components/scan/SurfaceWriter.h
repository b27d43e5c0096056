#pragma once
// Writes a triangulated surface as binary STL (the format every scan viewer opens),
// coordinates as given (float32), normals from the triangles' orientation.
#include <array>
#include <string>
#include <vector>

#include "framework/base/Types.h"

namespace sutura::scan {

// Throws std::runtime_error when the file cannot be written.
void writeBinaryStl(const std::string& path, const std::vector<Vec3>& vertices,
                    const std::vector<std::array<int, 3>>& triangles, const std::string& header = "sutura");

}  // namespace sutura::scan
