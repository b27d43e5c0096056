#include "framework/io/VtuWriter.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "framework/base/Error.h"
#include "framework/io/XmlText.h"

namespace sutura {

namespace {

constexpr int kVtkTriangle = 5;
constexpr int kVtkTetra = 10;

// Shortest round-trip decimal form (ASCII files are compared and read back exactly).
std::string number(double d) {
  char buffer[64];
  auto r = std::to_chars(buffer, buffer + sizeof buffer, d);
  return std::string(buffer, r.ptr);
}

void requireFinite(const std::string& array, const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      throw InputError("VTU array \"" + array + "\": value " + std::to_string(i) + " is " +
                       (std::isnan(v[i]) ? "NaN" : "infinite") + "; refusing to write it");
}

// Appends the little-endian bytes of a value (every supported machine is little-endian;
// the file says so in byte_order).
template <class T>
void appendBytes(std::vector<unsigned char>& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.insert(out.end(), bytes, bytes + sizeof(T));
}

// One DataArray element. Values are given as doubles or as 64-bit integers; `vtkType`
// is Float64, Int32, Int64 or UInt8.
struct DataArrayText {
  std::string name, vtkType;
  int components = 1;
  const double* reals = nullptr;
  const std::int64_t* ints = nullptr;
  std::size_t count = 0;  // scalar values (tuples * components)
};

void writeDataArray(std::string& out, const DataArrayText& a, VtuEncoding encoding,
                    const std::string& indent) {
  out += indent + "<DataArray type=\"" + a.vtkType + "\"";
  if (!a.name.empty()) out += " Name=\"" + xmlEscape(a.name) + "\"";
  if (a.components != 1) out += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
  out += std::string(" format=\"") + (encoding == VtuEncoding::Ascii ? "ascii" : "binary") + "\">\n";
  if (encoding == VtuEncoding::Ascii) {
    out += indent + "  ";
    int perLine = a.components == 1 ? 6 : a.components;
    for (std::size_t i = 0; i < a.count; ++i) {
      if (i) out += (i % static_cast<std::size_t>(perLine) == 0) ? "\n" + indent + "  " : " ";
      out += a.reals ? number(a.reals[i]) : std::to_string(a.ints[i]);
    }
    out += "\n";
  } else {
    std::vector<unsigned char> bytes;
    std::size_t width = a.vtkType == "UInt8" ? 1 : a.vtkType == "Int32" ? 4 : 8;
    appendBytes<std::uint64_t>(bytes, static_cast<std::uint64_t>(a.count * width));
    for (std::size_t i = 0; i < a.count; ++i) {
      if (a.vtkType == "Float64")
        appendBytes<double>(bytes, a.reals[i]);
      else if (a.vtkType == "Int64")
        appendBytes<std::int64_t>(bytes, a.ints[i]);
      else if (a.vtkType == "Int32")
        appendBytes<std::int32_t>(bytes, static_cast<std::int32_t>(a.ints[i]));
      else
        appendBytes<std::uint8_t>(bytes, static_cast<std::uint8_t>(a.ints[i]));
    }
    out += indent + "  " + base64Encode(bytes.data(), bytes.size()) + "\n";
  }
  out += indent + "</DataArray>\n";
}

}  // namespace

VtuWriter::VtuWriter(Eigen::Matrix3Xd points) : points_(std::move(points)) {
  requireFinite("Points", points_.data(), static_cast<std::size_t>(points_.size()));
}

void VtuWriter::setTetrahedra(const std::vector<std::array<int, 4>>& tets) {
  cellNodes_.clear();
  for (std::size_t t = 0; t < tets.size(); ++t) {
    for (int n : tets[t])
      if (n < 0 || n >= pointCount())
        throw InputError("VTU: tetrahedron " + std::to_string(t) + " uses node " + std::to_string(n) +
                         " of " + std::to_string(pointCount()));
    cellNodes_.emplace_back(tets[t].begin(), tets[t].end());
  }
  cellType_ = kVtkTetra;
  cellData_.clear();
}

void VtuWriter::setTriangles(const std::vector<std::array<int, 3>>& triangles) {
  cellNodes_.clear();
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int n : triangles[t])
      if (n < 0 || n >= pointCount())
        throw InputError("VTU: triangle " + std::to_string(t) + " uses node " + std::to_string(n) + " of " +
                         std::to_string(pointCount()));
    cellNodes_.emplace_back(triangles[t].begin(), triangles[t].end());
  }
  cellType_ = kVtkTriangle;
  cellData_.clear();
}

void VtuWriter::checkName(const std::string& name, const std::vector<Array>& existing) const {
  if (name.empty()) throw InputError("VTU: a data array needs a name");
  for (const auto& a : existing)
    if (a.name == name) throw InputError("VTU: two data arrays named \"" + name + "\"");
}

namespace {

// The values of a point or cell array: one per point or cell.
void requireCount(const char* kind, const std::string& name, std::size_t count, int expected,
                  const char* what = "values") {
  if (count != static_cast<std::size_t>(expected))
    throw InputError(std::string("VTU ") + kind + " array \"" + name + "\": " + std::to_string(count) + " " +
                     what + " for " + std::to_string(expected) + " " + kind + "s");
}

}  // namespace

void VtuWriter::addPointVectors(const std::string& name, const Eigen::Matrix3Xd& values) {
  checkName(name, pointData_);
  requireCount("point", name, static_cast<std::size_t>(values.cols()), pointCount(), "vectors");
  requireFinite(name, values.data(), static_cast<std::size_t>(values.size()));
  Array a{name, Kind::Float64, 3, std::vector<double>(values.data(), values.data() + values.size()), {}};
  pointData_.push_back(std::move(a));
}

void VtuWriter::addPointVectors(const std::string& name, const Vector& nodeMajor) {
  if (nodeMajor.size() != 3 * points_.cols())
    throw InputError("VTU point array \"" + name + "\": " + std::to_string(nodeMajor.size()) +
                     " values for " + std::to_string(pointCount()) + " points (3 each)");
  addPointVectors(name,
                  Eigen::Matrix3Xd(Eigen::Map<const Eigen::Matrix3Xd>(nodeMajor.data(), 3, points_.cols())));
}

void VtuWriter::addPointScalars(const std::string& name, const std::vector<double>& values) {
  checkName(name, pointData_);
  requireCount("point", name, values.size(), pointCount());
  requireFinite(name, values.data(), values.size());
  pointData_.push_back(Array{name, Kind::Float64, 1, values, {}});
}

void VtuWriter::addPointInts(const std::string& name, const std::vector<int>& values) {
  checkName(name, pointData_);
  requireCount("point", name, values.size(), pointCount());
  pointData_.push_back(Array{name, Kind::Int32, 1, {}, values});
}

void VtuWriter::addCellScalars(const std::string& name, const std::vector<double>& values) {
  checkName(name, cellData_);
  if (cellNodes_.empty()) throw InputError("VTU cell array \"" + name + "\": set the cells first");
  requireCount("cell", name, values.size(), cellCount());
  requireFinite(name, values.data(), values.size());
  cellData_.push_back(Array{name, Kind::Float64, 1, values, {}});
}

void VtuWriter::addCellInts(const std::string& name, const std::vector<int>& values) {
  checkName(name, cellData_);
  if (cellNodes_.empty()) throw InputError("VTU cell array \"" + name + "\": set the cells first");
  requireCount("cell", name, values.size(), cellCount());
  cellData_.push_back(Array{name, Kind::Int32, 1, {}, values});
}

void VtuWriter::addFieldScalar(const std::string& name, double value) {
  requireFinite(name, &value, 1);
  fieldData_.push_back(FieldValue{name, "Float64", value, 0, {}});
}
void VtuWriter::addFieldInt(const std::string& name, int value) {
  fieldData_.push_back(FieldValue{name, "Int32", 0, value, {}});
}
void VtuWriter::addFieldString(const std::string& name, const std::string& value) {
  fieldData_.push_back(FieldValue{name, "String", 0, 0, value});
}

// Field data stays ASCII whatever the encoding: a handful of values a user may read.
void VtuWriter::appendFieldData(std::string& out) const {
  if (fieldData_.empty()) return;
  out += "    <FieldData>\n";
  for (const auto& f : fieldData_) {
    out += "      <DataArray type=\"" + f.type + "\" Name=\"" + xmlEscape(f.name) +
           "\" NumberOfTuples=\"1\" format=\"ascii\">\n        ";
    if (f.type == "Float64") {
      out += number(f.real);
    } else if (f.type == "Int32") {
      out += std::to_string(f.integer);
    } else {
      // VTK's ASCII form of a string array: character codes, each string ended by 0.
      for (unsigned char c : f.text) out += std::to_string(static_cast<int>(c)) + " ";
      out += "0";
    }
    out += "\n      </DataArray>\n";
  }
  out += "    </FieldData>\n";
}

void VtuWriter::appendDataGroup(std::string& out, const char* tag, const std::vector<Array>& arrays,
                                VtuEncoding encoding) {
  if (arrays.empty()) return;
  out += std::string("      <") + tag + ">\n";
  for (const auto& a : arrays) {
    std::vector<std::int64_t> ints(a.ints.begin(), a.ints.end());
    DataArrayText d{a.name,
                    a.kind == Kind::Float64 ? "Float64" : "Int32",
                    a.components,
                    a.kind == Kind::Float64 ? a.reals.data() : nullptr,
                    a.kind == Kind::Int32 ? ints.data() : nullptr,
                    a.kind == Kind::Float64 ? a.reals.size() : a.ints.size()};
    writeDataArray(out, d, encoding, "        ");
  }
  out += std::string("      </") + tag + ">\n";
}

void VtuWriter::appendPointsAndCells(std::string& out, VtuEncoding encoding) const {
  out += "      <Points>\n";
  writeDataArray(out,
                 DataArrayText{"Points", "Float64", 3, points_.data(), nullptr,
                               static_cast<std::size_t>(points_.size())},
                 encoding, "        ");
  out += "      </Points>\n";

  std::vector<std::int64_t> connectivity, offsets, types;
  for (const auto& cell : cellNodes_) {
    connectivity.insert(connectivity.end(), cell.begin(), cell.end());
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    types.push_back(cellType_);
  }
  out += "      <Cells>\n";
  writeDataArray(out,
                 DataArrayText{"connectivity", "Int64", 1, nullptr, connectivity.data(), connectivity.size()},
                 encoding, "        ");
  writeDataArray(out, DataArrayText{"offsets", "Int64", 1, nullptr, offsets.data(), offsets.size()}, encoding,
                 "        ");
  writeDataArray(out, DataArrayText{"types", "UInt8", 1, nullptr, types.data(), types.size()}, encoding,
                 "        ");
  out += "      </Cells>\n";
}

std::string VtuWriter::toString(VtuEncoding encoding) const {
  if (cellNodes_.empty()) throw InputError("VTU: no cells to write (set tetrahedra or triangles)");
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out +=
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  out += "  <UnstructuredGrid>\n";
  appendFieldData(out);
  out += "    <Piece NumberOfPoints=\"" + std::to_string(pointCount()) + "\" NumberOfCells=\"" +
         std::to_string(cellCount()) + "\">\n";
  appendDataGroup(out, "PointData", pointData_, encoding);
  appendDataGroup(out, "CellData", cellData_, encoding);
  appendPointsAndCells(out, encoding);
  out += "    </Piece>\n";
  out += "  </UnstructuredGrid>\n";
  out += "</VTKFile>\n";
  return out;
}

void VtuWriter::write(const std::string& path, VtuEncoding encoding) const {
  std::string text = toString(encoding);
  std::ofstream file(path, std::ios::binary);
  if (!file) throw InputError("cannot open \"" + path + "\" for writing");
  file << text;
  file.close();
  if (!file) throw InputError("could not write \"" + path + "\" (disk full?)");
}

// ---- base64 -------------------------------------------------------------------

namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}

std::string base64Encode(const unsigned char* data, std::size_t size) {
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    std::uint32_t chunk = static_cast<std::uint32_t>(data[i]) << 16;
    if (i + 1 < size) chunk |= static_cast<std::uint32_t>(data[i + 1]) << 8;
    if (i + 2 < size) chunk |= data[i + 2];
    out += kAlphabet[(chunk >> 18) & 63];
    out += kAlphabet[(chunk >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(chunk >> 6) & 63] : '=';
    out += i + 2 < size ? kAlphabet[chunk & 63] : '=';
  }
  return out;
}

std::vector<unsigned char> base64Decode(const std::string& text) {
  std::vector<unsigned char> out;
  std::uint32_t chunk = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=' || c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    const char* p = std::strchr(kAlphabet, c);
    if (!p || c == '\0') throw InputError(std::string("base64: invalid character '") + c + "'");
    chunk = (chunk << 6) | static_cast<std::uint32_t>(p - kAlphabet);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((chunk >> bits) & 0xFF));
    }
  }
  return out;
}

// ---- .pvd ---------------------------------------------------------------------

std::string pvdCollection(const std::vector<PvdEntry>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n";
  out += "  <Collection>\n";
  for (const auto& e : entries) {
    if (!std::isfinite(e.timestep)) throw InputError("PVD: timestep of \"" + e.file + "\" is not finite");
    out +=
        "    <DataSet timestep=\"" + number(e.timestep) + "\" part=\"0\" file=\"" + xmlEscape(e.file) + "\"";
    if (!e.name.empty()) out += " name=\"" + xmlEscape(e.name) + "\"";
    out += "/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace sutura
