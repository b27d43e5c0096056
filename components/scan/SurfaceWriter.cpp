#include "components/scan/SurfaceWriter.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace sutura::scan {

void writeBinaryStl(const std::string& path, const std::vector<Vec3>& vertices,
                    const std::vector<std::array<int, 3>>& triangles, const std::string& header) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  char head[80];
  std::memset(head, ' ', sizeof head);
  std::memcpy(head, header.data(), std::min<size_t>(header.size(), sizeof head));
  out.write(head, sizeof head);
  const std::uint32_t n = static_cast<std::uint32_t>(triangles.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : triangles) {
    const Vec3 &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    Vec3 normal = (b - a).cross(c - a);
    if (normal.norm() > 0) normal.normalize();
    float record[12];
    for (int q = 0; q < 3; ++q) {
      record[q] = static_cast<float>(normal[q]);
      record[3 + q] = static_cast<float>(a[q]);
      record[6 + q] = static_cast<float>(b[q]);
      record[9 + q] = static_cast<float>(c[q]);
    }
    out.write(reinterpret_cast<const char*>(record), sizeof record);
    out.write("\0\0", 2);
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace sutura::scan
