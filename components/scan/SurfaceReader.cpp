#include "components/scan/SurfaceReader.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <unordered_map>

#include "framework/base/Error.h"
#include "framework/base/InputFile.h"
#include "framework/mechanics/mesh/TextScanner.h"

namespace sutura::scan {
namespace {

using mesh::Line;
using mesh::TextScanner;

[[noreturn]] void failAt(const std::string& file, int line, const std::string& message) {
  throw MeshError(message, SourceLocation{file, line});
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

void checkFinite(const std::string& file, int line, const Vec3& p, size_t vertex) {
  if (!p.allFinite())
    failAt(file, line,
           "vertex " + std::to_string(vertex + 1) + " has a coordinate that is not finite (NaN or infinite)");
}

// Merges bit-identical vertices of per-triangle vertex lists (STL).
class VertexMerger {
 public:
  VertexMerger(TriangleSurface& s, size_t expected) : s_(s) { index_.reserve(expected); }
  int add(const Vec3& p) {
    Key k;
    std::memcpy(k.bits.data(), p.data(), sizeof(double) * 3);
    for (auto& b : k.bits)
      if (b == (std::uint64_t(1) << 63)) b = 0;  // -0.0 == 0.0
    auto [it, inserted] = index_.try_emplace(k, static_cast<int>(s_.vertices.size()));
    if (inserted) s_.vertices.push_back(p);
    return it->second;
  }

 private:
  struct Key {
    std::array<std::uint64_t, 3> bits;
    bool operator==(const Key& o) const { return bits == o.bits; }
  };
  struct Hash {
    size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (auto b : k.bits) h = (h ^ b) * 1099511628211ull + (b >> 29);
      return static_cast<size_t>(h);
    }
  };
  TriangleSurface& s_;
  std::unordered_map<Key, int, Hash> index_;
};

template <class T>
T readLittle(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

bool looksLikeBinaryStl(const std::string& b) {
  if (b.size() < 84) return false;
  const std::uint64_t n = readLittle<std::uint32_t>(b.data() + 80);
  if (b.size() == 84 + 50 * n) return true;
  // An ASCII file starts with "solid" and holds "facet"; a binary one may start with
  // "solid" too (some exporters), but then its size gives it away above.
  const bool solid = b.compare(0, 5, "solid") == 0;
  return !(solid && b.find("facet", 5) != std::string::npos);
}

TriangleSurface parseBinaryStl(const std::string& b, const std::string& file) {
  TriangleSurface s;
  s.file = file;
  const std::uint64_t n = readLittle<std::uint32_t>(b.data() + 80);
  if (b.size() < 84 + 50 * n)
    failAt(file, 0,
           "binary STL truncated: its header announces " + std::to_string(n) + " triangles (" +
               std::to_string(84 + 50 * n) + " bytes) but the file has " + std::to_string(b.size()) +
               " bytes");
  if (b.size() > 84 + 50 * n)
    failAt(file, 0,
           "binary STL of " + std::to_string(b.size()) + " bytes, not the " + std::to_string(84 + 50 * n) +
               " its header's " + std::to_string(n) + " triangles need (damaged file?)");
  VertexMerger merge(s, n / 2 + 3);
  s.triangles.reserve(n);
  s.vertices.reserve(n / 2 + 3);
  for (std::uint64_t t = 0; t < n; ++t) {
    const char* rec = b.data() + 84 + 50 * t + 12;  // skip the normal
    std::array<int, 3> tri;
    for (int c = 0; c < 3; ++c) {
      Vec3 p;
      for (int q = 0; q < 3; ++q) p[q] = readLittle<float>(rec + 12 * c + 4 * q);
      if (!p.allFinite())
        failAt(
            file, 0,
            "triangle " + std::to_string(t + 1) + " has a coordinate that is not finite (NaN or infinite)");
      tri[c] = merge.add(p);
    }
    s.triangles.push_back(tri);
  }
  return s;
}

TriangleSurface parseAsciiStl(const std::string& b, const std::string& file) {
  TriangleSurface s;
  s.file = file;
  VertexMerger merge(s, b.size() / 200);
  TextScanner in(b, file);
  Line line;
  std::vector<int> loop;
  int loopLine = 0;
  bool inSolid = false;
  while (in.nextLine(line)) {
    const std::string key = lower(std::string(line.tokens[0]));
    if (key == "solid") {
      inSolid = true;
    } else if (key == "vertex") {
      if (line.tokens.size() != 4) in.fail(line.number, "a vertex line needs 3 coordinates");
      Vec3 p;
      for (int q = 0; q < 3; ++q) p[q] = in.toDouble({line.tokens[q + 1], line.number}, "a coordinate");
      checkFinite(file, line.number, p, s.vertices.size());
      loop.push_back(merge.add(p));
    } else if (key == "outer") {
      loop.clear();
      loopLine = line.number;
    } else if (key == "endloop") {
      if (loop.size() < 3) in.fail(line.number, "a facet loop needs at least 3 vertices");
      for (size_t q = 1; q + 1 < loop.size(); ++q) s.triangles.push_back({loop[0], loop[q], loop[q + 1]});
      loop.clear();
    } else if (key == "facet" || key == "endfacet" || key == "endsolid") {
      if (key == "endsolid") inSolid = false;
    } else {
      in.fail(line.number, "unexpected '" + std::string(line.tokens[0]) + "' in an ASCII STL file");
    }
  }
  if (!loop.empty()) failAt(file, loopLine, "file ends inside a facet (truncated?)");
  if (inSolid && !s.triangles.empty()) failAt(file, in.line(), "file ends before 'endsolid' (truncated?)");
  return s;
}

TriangleSurface parseObj(const std::string& b, const std::string& file) {
  TriangleSurface s;
  s.file = file;
  TextScanner in(b, file);
  Line line;
  struct Face {
    std::vector<long long> v;
    int line;
  };
  std::vector<Face> faces;
  while (in.nextLine(line)) {
    const std::string_view key = line.tokens[0];
    if (key == "v") {
      if (line.tokens.size() < 4 || line.tokens.size() > 7)
        in.fail(line.number, "a vertex line 'v' needs 3 coordinates (and an optional weight or colour)");
      Vec3 p;
      for (int q = 0; q < 3; ++q) p[q] = in.toDouble({line.tokens[q + 1], line.number}, "a coordinate");
      checkFinite(file, line.number, p, s.vertices.size());
      s.vertices.push_back(p);
    } else if (key == "f") {
      if (line.tokens.size() < 4) in.fail(line.number, "a face needs at least 3 vertices");
      Face f{{}, line.number};
      for (size_t q = 1; q < line.tokens.size(); ++q) {
        std::string_view t = line.tokens[q];
        t = t.substr(0, t.find('/'));  // v/vt/vn
        long long v = in.toInt({t, line.number}, "a vertex index");
        if (v < 0) v = static_cast<long long>(s.vertices.size()) + 1 + v;  // relative index
        if (v < 1)
          in.fail(line.number, "vertex index " + std::string(line.tokens[q]) + " refers to no vertex");
        f.v.push_back(v - 1);
      }
      faces.push_back(std::move(f));
    }
    // Everything else (vt, vn, g, o, s, usemtl, mtllib, comments) carries nothing we use.
    else if (key[0] != '#' && key != "vt" && key != "vn" && key != "vp" && key != "g" && key != "o" &&
             key != "s" && key != "usemtl" && key != "mtllib" && key != "l" && key != "p")
      in.fail(line.number, "unexpected '" + std::string(key) + "' in an OBJ file");
  }
  const long long nv = static_cast<long long>(s.vertices.size());
  for (const Face& f : faces) {
    for (long long v : f.v)
      if (v >= nv)
        failAt(file, f.line,
               "vertex index " + std::to_string(v + 1) + " out of range: the file has " + std::to_string(nv) +
                   " vertices");
    for (size_t q = 1; q + 1 < f.v.size(); ++q)
      s.triangles.push_back({int(f.v[0]), int(f.v[q]), int(f.v[q + 1])});
  }
  return s;
}

// --- PLY -------------------------------------------------------------------------------

enum class PlyFormat { Ascii, Little, Big };

struct PlyProperty {
  std::string name;
  std::string type;       // scalar type, or the item type of a list
  std::string countType;  // list count type; empty for a scalar
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

int plySize(const std::string& type, const std::string& file, int line) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  failAt(file, line, "unknown PLY property type '" + type + "'");
}

// One binary PLY value as a double.
double plyValue(const char* p, const std::string& type, bool big) {
  char buf[8];
  const int n = (type == "double" || type == "float64")                                        ? 8
                : (type == "char" || type == "uchar" || type == "int8" || type == "uint8")     ? 1
                : (type == "short" || type == "ushort" || type == "int16" || type == "uint16") ? 2
                                                                                               : 4;
  std::memcpy(buf, p, n);
  if (big != (std::endian::native == std::endian::big)) std::reverse(buf, buf + n);
  if (type == "char" || type == "int8") return readLittle<std::int8_t>(buf);
  if (type == "uchar" || type == "uint8") return readLittle<std::uint8_t>(buf);
  if (type == "short" || type == "int16") return readLittle<std::int16_t>(buf);
  if (type == "ushort" || type == "uint16") return readLittle<std::uint16_t>(buf);
  if (type == "int" || type == "int32") return readLittle<std::int32_t>(buf);
  if (type == "uint" || type == "uint32") return readLittle<std::uint32_t>(buf);
  if (type == "float" || type == "float32") return readLittle<float>(buf);
  return readLittle<double>(buf);
}

TriangleSurface parsePly(const std::string& b, const std::string& file) {
  TriangleSurface s;
  s.file = file;
  // Header: text lines up to end_header.
  const size_t endHeader = b.find("end_header");
  if (b.compare(0, 3, "ply") != 0) failAt(file, 1, "not a PLY file (it does not start with 'ply')");
  if (endHeader == std::string::npos) failAt(file, 0, "PLY header has no 'end_header' (truncated?)");
  size_t bodyStart = b.find('\n', endHeader);
  bodyStart = bodyStart == std::string::npos ? b.size() : bodyStart + 1;
  TextScanner header(b.substr(0, bodyStart), file);
  Line line;
  PlyFormat format = PlyFormat::Ascii;
  bool haveFormat = false;
  std::vector<PlyElement> elements;
  while (header.nextLine(line)) {
    const std::string_view key = line.tokens[0];
    if (key == "format") {
      if (line.tokens.size() < 2) header.fail(line.number, "'format' needs a value");
      const std::string_view f = line.tokens[1];
      if (f == "ascii")
        format = PlyFormat::Ascii;
      else if (f == "binary_little_endian")
        format = PlyFormat::Little;
      else if (f == "binary_big_endian")
        format = PlyFormat::Big;
      else
        header.fail(line.number, "unknown PLY format '" + std::string(f) + "'");
      haveFormat = true;
    } else if (key == "element") {
      if (line.tokens.size() != 3) header.fail(line.number, "'element' needs a name and a count");
      elements.push_back({std::string(line.tokens[1]),
                          header.toIntIn({line.tokens[2], line.number}, "an element count", 0, 100'000'000),
                          {}});
    } else if (key == "property") {
      if (elements.empty()) header.fail(line.number, "'property' before any 'element'");
      PlyProperty p;
      if (line.tokens.size() == 5 && line.tokens[1] == "list")
        p = {std::string(line.tokens[4]), std::string(line.tokens[3]), std::string(line.tokens[2])};
      else if (line.tokens.size() == 3)
        p = {std::string(line.tokens[2]), std::string(line.tokens[1]), ""};
      else
        header.fail(line.number, "a property is 'property TYPE NAME' or 'property list COUNT ITEM NAME'");
      plySize(p.type, file, line.number);
      if (!p.countType.empty()) plySize(p.countType, file, line.number);
      elements.back().properties.push_back(p);
    } else if (key != "ply" && key != "comment" && key != "obj_info" && key != "end_header") {
      header.fail(line.number, "unexpected '" + std::string(key) + "' in a PLY header");
    }
  }
  if (!haveFormat) failAt(file, 1, "PLY header has no 'format' line");
  const int headerLines = header.line();

  // Body: vertices (x, y, z) and faces (vertex_indices / vertex_index).
  const bool binary = format != PlyFormat::Ascii;
  const bool big = format == PlyFormat::Big;
  TextScanner text(binary ? std::string() : b.substr(bodyStart), file, headerLines);
  size_t pos = bodyStart;
  std::vector<std::vector<long long>> faces;
  std::vector<int> faceLines;
  for (const PlyElement& e : elements) {
    const bool isVertex = e.name == "vertex", isFace = e.name == "face";
    int ix = -1, iy = -1, iz = -1, iList = -1;
    for (size_t q = 0; q < e.properties.size(); ++q) {
      const auto& n = e.properties[q].name;
      if (n == "x") ix = int(q);
      if (n == "y") iy = int(q);
      if (n == "z") iz = int(q);
      if ((n == "vertex_indices" || n == "vertex_index") && !e.properties[q].countType.empty())
        iList = int(q);
    }
    if (isVertex && (ix < 0 || iy < 0 || iz < 0)) failAt(file, 0, "PLY vertex element has no x, y and z");
    if (isFace && iList < 0) failAt(file, 0, "PLY face element has no list property vertex_indices");
    for (long long r = 0; r < e.count; ++r) {
      Vec3 p = Vec3::Zero();
      std::vector<long long> face;
      int recordLine = 0;
      for (size_t q = 0; q < e.properties.size(); ++q) {
        const PlyProperty& pr = e.properties[q];
        auto scalar = [&](const std::string& type, const std::string& what) -> double {
          if (!binary) {
            const mesh::Token t = text.expectToken(what + " of " + e.name + " " + std::to_string(r + 1));
            recordLine = t.line;
            return text.toDouble(t, what);
          }
          const int size = plySize(type, file, 0);
          if (pos + size > b.size())
            failAt(file, 0,
                   "binary PLY truncated: it ends in " + e.name + " " + std::to_string(r + 1) + " of " +
                       std::to_string(e.count));
          const double v = plyValue(b.data() + pos, type, big);
          pos += size;
          return v;
        };
        if (pr.countType.empty()) {
          const double v = scalar(pr.type, "property " + pr.name);
          if (int(q) == ix) p.x() = v;
          if (int(q) == iy) p.y() = v;
          if (int(q) == iz) p.z() = v;
        } else {
          const double count = scalar(pr.countType, "list count");
          if (!(count >= 0 && count <= 1000 && count == std::floor(count)))
            failAt(file, recordLine, "bad list count in " + e.name + " " + std::to_string(r + 1));
          for (int c = 0; c < int(count); ++c) {
            const double v = scalar(pr.type, "list item");
            if (int(q) == iList) face.push_back(static_cast<long long>(v));
          }
        }
      }
      if (isVertex) {
        checkFinite(file, recordLine, p, s.vertices.size());
        s.vertices.push_back(p);
      } else if (isFace) {
        if (face.size() < 3)
          failAt(file, recordLine, "face " + std::to_string(r + 1) + " has fewer than 3 vertices");
        faces.push_back(std::move(face));
        faceLines.push_back(recordLine);
      }
    }
  }
  if (binary ? pos != b.size() : !text.atEnd())
    failAt(file, binary ? 0 : text.line(), "PLY file has data after its last element (damaged file?)");
  const long long nv = static_cast<long long>(s.vertices.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    for (long long v : faces[f])
      if (v < 0 || v >= nv)
        failAt(file, faceLines[f],
               "face " + std::to_string(f + 1) + ": vertex index " + std::to_string(v) +
                   " out of range (the file has " + std::to_string(nv) + " vertices, numbered from 0)");
    for (size_t q = 1; q + 1 < faces[f].size(); ++q)
      s.triangles.push_back({int(faces[f][0]), int(faces[f][q]), int(faces[f][q + 1])});
  }
  return s;
}

}  // namespace

TriangleSurface parseSurface(const std::string& bytes, const std::string& format, const std::string& file) {
  if (bytes.empty()) failAt(file, 0, "the surface file is empty");
  TriangleSurface s;
  if (format == "stl")
    s = looksLikeBinaryStl(bytes) ? parseBinaryStl(bytes, file) : parseAsciiStl(bytes, file);
  else if (format == "obj")
    s = parseObj(bytes, file);
  else if (format == "ply")
    s = parsePly(bytes, file);
  else
    failAt(file, 0, "unknown surface format '" + format + "': give an .stl, .obj or .ply file");
  if (s.triangles.empty()) failAt(file, 0, "the surface file has no triangles");
  return s;
}

TriangleSurface readSurface(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext != ".stl" && ext != ".obj" && ext != ".ply")
    failAt(path, 0, "unknown surface file extension '" + ext + "': give an .stl, .obj or .ply file");
  return parseSurface(readInputFile<MeshError>(path, "surface file"), ext.substr(1), path);
}

}  // namespace sutura::scan
