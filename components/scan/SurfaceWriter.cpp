#include "components/scan/SurfaceWriter.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sutura::scan {
namespace {

template <class T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // little-endian machines only (as the PLY says)
  out.append(bytes, sizeof(T));
}

// One line of text: no line breaks in a comment.
std::string oneLine(std::string s) {
  std::replace_if(
      s.begin(), s.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return s;
}

std::string stl(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles,
                const std::string& header) {
  std::string out;
  out.reserve(84 + 50 * triangles.size());
  char head[80];
  std::memset(head, ' ', sizeof head);
  std::memcpy(head, header.data(), std::min<size_t>(header.size(), sizeof head));
  out.append(head, sizeof head);
  put(out, static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    const Vec3 &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    Vec3 normal = (b - a).cross(c - a);
    if (normal.norm() > 0) normal.normalize();
    for (const Vec3* v : {static_cast<const Vec3*>(&normal), &a, &b, &c})
      for (int q = 0; q < 3; ++q) put(out, static_cast<float>((*v)[q]));
    out.append("\0\0", 2);
  }
  return out;
}

std::string ply(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles,
                const std::string& header, const VertexScalar* scalar) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment " + oneLine(header) + "\nelement vertex " +
                    std::to_string(vertices.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\n";
  if (scalar) out += "property float " + scalar->name + "\n";
  out += "element face " + std::to_string(triangles.size()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t v = 0; v < vertices.size(); ++v) {
    for (int q = 0; q < 3; ++q) put(out, static_cast<float>(vertices[v][q]));
    if (scalar) put(out, static_cast<float>(scalar->values[v]));
  }
  for (const auto& t : triangles) {
    put(out, static_cast<std::uint8_t>(3));
    for (int c : t) put(out, static_cast<std::int32_t>(c));
  }
  return out;
}

std::string obj(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles,
                const std::string& header) {
  std::string out = "# " + oneLine(header) + "\n";
  char line[160];
  for (const Vec3& p : vertices) {
    // The shortest decimals that read back to the same double.
    char* at = line;
    *at++ = 'v';
    for (int q = 0; q < 3; ++q) {
      *at++ = ' ';
      at = std::to_chars(at, line + sizeof line, p[q]).ptr;
    }
    *at++ = '\n';
    out.append(line, at);
  }
  for (const auto& t : triangles) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out += line;
  }
  return out;
}

}  // namespace

std::optional<SurfaceFormat> surfaceFormatNamed(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  if (n == "stl") return SurfaceFormat::Stl;
  if (n == "ply") return SurfaceFormat::Ply;
  if (n == "obj") return SurfaceFormat::Obj;
  return std::nullopt;
}

const char* surfaceFormatExtension(SurfaceFormat format) {
  switch (format) {
    case SurfaceFormat::Stl:
      return "stl";
    case SurfaceFormat::Ply:
      return "ply";
    case SurfaceFormat::Obj:
      return "obj";
  }
  return "stl";
}

std::string encodeSurface(SurfaceFormat format, const std::vector<Vec3>& vertices,
                          const std::vector<std::array<int, 3>>& triangles, const std::string& header,
                          const VertexScalar* scalar) {
  if (scalar && scalar->values.size() != vertices.size())
    throw std::invalid_argument("encodeSurface: " + std::to_string(scalar->values.size()) + " values of " +
                                scalar->name + " for " + std::to_string(vertices.size()) + " vertices");
  switch (format) {
    case SurfaceFormat::Stl:
      return stl(vertices, triangles, header);
    case SurfaceFormat::Ply:
      return ply(vertices, triangles, header, scalar);
    case SurfaceFormat::Obj:
      return obj(vertices, triangles, header);
  }
  return {};
}

void writeSurface(const std::string& path, SurfaceFormat format, const std::vector<Vec3>& vertices,
                  const std::vector<std::array<int, 3>>& triangles, const std::string& header,
                  const VertexScalar* scalar) {
  namespace fs = std::filesystem;
  const std::string bytes = encodeSurface(format, vertices, triangles, header, scalar);
  const fs::path target(path);
  const fs::path temporary =
      target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  std::error_code ec;
  {
    std::ofstream out(temporary, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      fs::remove(temporary, ec);
      throw std::runtime_error("cannot write " + path);
    }
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw std::runtime_error("cannot write " + path);
  }
}

void writeBinaryStl(const std::string& path, const std::vector<Vec3>& vertices,
                    const std::vector<std::array<int, 3>>& triangles, const std::string& header) {
  writeSurface(path, SurfaceFormat::Stl, vertices, triangles, header);
}

}  // namespace sutura::scan
