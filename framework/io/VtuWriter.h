#pragma once
// VTK XML unstructured grid (.vtu) writer for ParaView: points, tetrahedra or triangles,
// point data (vectors, scalars, integers), cell data (scalars, integers) and field data
// (run-level flags such as "converged"). ASCII (readable, full precision) or base64
// binary (compact; ParaView's "binary" inline format with a UInt64 size header).
// Pure: knows nothing of components; exporters fill it.
#include <array>
#include <string>
#include <vector>

#include "framework/base/EnumWords.h"
#include "framework/base/Types.h"

namespace sutura {

enum class VtuEncoding { Ascii, Base64 };
SUTURA_ENUM_WORDS(VtuEncoding, {VtuEncoding::Base64, "base64"}, {VtuEncoding::Ascii, "ascii"})

class VtuWriter {
 public:
  // Points as columns (m). Every later array is checked against these counts.
  explicit VtuWriter(Eigen::Matrix3Xd points);

  // One kind of cell per file (the two uses: a volume mesh, a surface mesh).
  void setTetrahedra(const std::vector<std::array<int, 4>>& tets);
  void setTriangles(const std::vector<std::array<int, 3>>& triangles);

  // Point data: one 3-vector per point (columns), or node-major [3n + k] like positions.
  void addPointVectors(const std::string& name, const Eigen::Matrix3Xd& values);
  void addPointVectors(const std::string& name, const Vector& nodeMajor);
  void addPointScalars(const std::string& name, const std::vector<double>& values);
  void addPointInts(const std::string& name, const std::vector<int>& values);
  void addCellScalars(const std::string& name, const std::vector<double>& values);
  void addCellInts(const std::string& name, const std::vector<int>& values);
  // Field data: values attached to the whole data set (shown in ParaView's Information panel).
  void addFieldScalar(const std::string& name, double value);
  void addFieldInt(const std::string& name, int value);
  // A VTK String array: VTK and ParaView read it, meshio does not (the exporters use none).
  void addFieldString(const std::string& name, const std::string& value);

  int pointCount() const { return static_cast<int>(points_.cols()); }
  int cellCount() const { return static_cast<int>(cellNodes_.size()); }

  // The whole document. Throws InputError when no cells were set, and (for scalar data)
  // when a value is NaN or infinite, naming the array and the index: a file that
  // ParaView would show as valid must not hide an invalid number.
  std::string toString(VtuEncoding encoding = VtuEncoding::Base64) const;
  // Writes toString() to `path`; throws InputError naming the path when it cannot.
  void write(const std::string& path, VtuEncoding encoding = VtuEncoding::Base64) const;

 private:
  enum class Kind { Float64, Int32 };
  struct Array {
    std::string name;
    Kind kind = Kind::Float64;
    int components = 1;
    std::vector<double> reals;
    std::vector<int> ints;
  };
  struct FieldValue {
    std::string name;
    std::string type;  // "Float64", "Int32" or "String"
    double real = 0;
    int integer = 0;
    std::string text;
  };
  void checkName(const std::string& name, const std::vector<Array>& existing) const;
  // The parts of the file, appended to `out`.
  void appendFieldData(std::string& out) const;
  static void appendDataGroup(std::string& out, const char* tag, const std::vector<Array>& arrays,
                              VtuEncoding encoding);
  void appendPointsAndCells(std::string& out, VtuEncoding encoding) const;

  Eigen::Matrix3Xd points_;
  std::vector<std::vector<int>> cellNodes_;
  int cellType_ = 0;  // VTK: 10 tetra, 5 triangle
  std::vector<Array> pointData_, cellData_;
  std::vector<FieldValue> fieldData_;
};

// base64 (RFC 4648, with padding): used by the binary encoding; exposed for tests.
std::string base64Encode(const unsigned char* data, std::size_t size);
std::vector<unsigned char> base64Decode(const std::string& text);

// A ParaView collection (.pvd) listing data files, e.g. one per stage, so that they open
// as one time series. `files` are written relative to the .pvd's folder as given.
struct PvdEntry {
  double timestep = 0;
  std::string file;
  std::string name;  // shown as the entry's "name" attribute; may be empty
};
std::string pvdCollection(const std::vector<PvdEntry>& entries);

}  // namespace sutura
