// Legacy VTK (.vtk) ASCII unstructured grids.
#include <algorithm>
#include <cctype>

#include "framework/base/PrintableText.h"
#include "framework/mechanics/mesh/TextScanner.h"
#include "framework/mechanics/mesh/VtkReader.h"

namespace sutura::mesh {
namespace {

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

bool isIntegerType(const std::string& type) {
  const std::string t = upper(type);
  return t != "FLOAT" && t != "DOUBLE" && t != "BIT";
}

bool isSectionKeyword(const std::string& word) {
  static const char* kWords[] = {"POINTS",        "CELLS",       "CELL_TYPES", "CELL_DATA",
                                 "POINT_DATA",    "FIELD",       "METADATA",   "SCALARS",
                                 "VECTORS",       "NORMALS",     "TENSORS",    "TEXTURE_COORDINATES",
                                 "COLOR_SCALARS", "LOOKUP_TABLE"};
  for (const char* w : kWords)
    if (word == w) return true;
  return false;
}

class LegacyParser {
 public:
  LegacyParser(TextScanner scanner, const VtkReadOptions& options, int version)
      : s_(std::move(scanner)), options_(options), version_(version) {
    grid_.file = s_.file();
  }

  VtkGrid parse() {
    const Token format = s_.expectToken("ASCII or BINARY");
    if (upper(format.text) == "BINARY")
      s_.fail(format.line, "binary legacy VTK files are not supported; save as ASCII");
    if (upper(format.text) != "ASCII")
      s_.fail(format.line, "expected ASCII on the third line, found '" + printableText(format.text) + "'");
    const Token dataset = s_.expectToken("DATASET");
    if (upper(dataset.text) != "DATASET")
      s_.fail(dataset.line, "expected DATASET, found '" + printableText(dataset.text) + "'");
    const Token kind = s_.expectToken("data set type");
    if (upper(kind.text) != "UNSTRUCTURED_GRID")
      s_.fail(kind.line, "data set type " + printableText(kind.text) +
                             " is not supported; a tetrahedral UNSTRUCTURED_GRID is needed");
    bool havePoints = false, haveCells = false, haveTypes = false;
    std::vector<long long> cellTypes;
    int typesLine = 0;
    while (auto t = s_.nextToken()) {
      const std::string key = upper(t->text);
      if (key == "POINTS") {
        readPoints(*t);
        havePoints = true;
      } else if (key == "CELLS") {
        readCells(*t);
        haveCells = true;
      } else if (key == "CELL_TYPES") {
        typesLine = t->line;
        const long long n = count("number of cell types");
        for (long long i = 0; i < n; ++i)
          cellTypes.push_back(s_.toIntIn(s_.expectToken("cell type"), "cell type", 0, 255));
        haveTypes = true;
      } else if (key == "CELL_DATA" || key == "POINT_DATA") {
        attributes_ = key == "CELL_DATA" ? &grid_.cellArrays : &grid_.pointArrays;
        attributeCount_ = count("number of data values");
        attributeLine_ = t->line;
      } else if (key == "FIELD") {
        readField(*t);
      } else if (key == "METADATA") {
        skipMetadata();
      } else if (key == "SCALARS" || key == "VECTORS" || key == "NORMALS" || key == "TENSORS" ||
                 key == "TEXTURE_COORDINATES" || key == "COLOR_SCALARS" || key == "LOOKUP_TABLE") {
        readAttribute(key, *t);
      } else {
        s_.fail(t->line, "unexpected '" + printableText(t->text) +
                             "' (expected POINTS, CELLS, CELL_TYPES, CELL_DATA or POINT_DATA)");
      }
    }
    if (!havePoints) s_.fail(s_.line(), "no POINTS section (truncated file?)");
    if (!haveCells) s_.fail(s_.line(), "no CELLS section (truncated file?)");
    if (!haveTypes) s_.fail(s_.line(), "no CELL_TYPES section (truncated file?)");
    if (cellTypes.size() != grid_.cells.size())
      s_.fail(typesLine, "CELL_TYPES lists " + std::to_string(cellTypes.size()) + " types for " +
                             std::to_string(grid_.cells.size()) + " cells");
    for (size_t c = 0; c < cellTypes.size(); ++c) grid_.cells[c].type = static_cast<int>(cellTypes[c]);
    grid_.lastLine = std::max(1, s_.line());
    return std::move(grid_);
  }

 private:
  long long count(const std::string& what) {
    const Token t = s_.expectToken(what);
    const long long n = s_.toInt(t, what);
    if (n < 0) s_.fail(t.line, what + " is negative");
    return n;
  }
  // A count stored as int (numbers of components): range-checked before it is narrowed.
  int smallCount(const std::string& what, int max) {
    return static_cast<int>(s_.toIntIn(s_.expectToken(what), what, 0, max));
  }
  // tuples x components values, refused when the product cannot be a real array.
  long long product(long long tuples, long long components, int line, const std::string& what) {
    long long total = 0;
    if (__builtin_mul_overflow(tuples, components, &total))
      s_.fail(line, what + ": " + std::to_string(tuples) + " x " + std::to_string(components) +
                        " values is more than any file holds");
    return total;
  }

  void readPoints(const Token& at) {
    if (!grid_.points.empty()) s_.fail(at.line, "a second POINTS section");
    const long long n = count("number of points");
    s_.expectToken("point data type");
    for (long long i = 0; i < n; ++i) {
      const Token x = s_.expectToken("point coordinates");
      Vec3 p;
      p.x() = s_.toDouble(x, "x of point " + std::to_string(i));
      p.y() = s_.expectDouble("y of point " + std::to_string(i));
      p.z() = s_.expectDouble("z of point " + std::to_string(i));
      grid_.points.push_back(p);
      grid_.pointLines.push_back(x.line);
    }
  }

  void readCells(const Token& at) {
    if (!grid_.cells.empty()) s_.fail(at.line, "a second CELLS section");
    const long long first = count("number of cells"), second = count("size of the cell list");
    const auto next = s_.peekToken();
    if (version_ >= 5 || (next && upper(next->text) == "OFFSETS")) {
      // CELLS nOffsets nConnectivity / OFFSETS type ... / CONNECTIVITY type ...
      const Token o = s_.expectToken("OFFSETS");
      if (upper(o.text) != "OFFSETS")
        s_.fail(o.line, "expected OFFSETS, found '" + printableText(o.text) + "'");
      s_.expectToken("offset type");
      std::vector<long long> offsets;
      for (long long i = 0; i < first; ++i) offsets.push_back(s_.expectInt("cell offset"));
      const Token c = s_.expectToken("CONNECTIVITY");
      if (upper(c.text) != "CONNECTIVITY")
        s_.fail(c.line, "expected CONNECTIVITY, found '" + printableText(c.text) + "'");
      s_.expectToken("connectivity type");
      std::vector<long long> conn;
      std::vector<int> lines;
      for (long long i = 0; i < second; ++i) {
        const Token t = s_.expectToken("cell connectivity");
        conn.push_back(s_.toInt(t, "point index"));
        lines.push_back(t.line);
      }
      if (offsets.empty()) return;
      if (offsets.front() != 0 || offsets.back() != second)
        s_.fail(o.line, "OFFSETS must run from 0 to the connectivity size " + std::to_string(second));
      for (size_t i = 0; i + 1 < offsets.size(); ++i) {
        if (offsets[i + 1] < offsets[i]) s_.fail(o.line, "OFFSETS decrease at cell " + std::to_string(i));
        if (offsets[i + 1] > second)
          s_.fail(o.line, "offset " + std::to_string(offsets[i + 1]) + " of cell " + std::to_string(i) +
                              " is beyond the connectivity size " + std::to_string(second));
        VtkCell cell;
        cell.nodes.assign(conn.begin() + offsets[i], conn.begin() + offsets[i + 1]);
        cell.line = offsets[i] < second ? lines[offsets[i]] : c.line;
        checkIndices(cell, static_cast<long long>(i));
        grid_.cells.push_back(std::move(cell));
      }
      return;
    }
    long long used = 0;
    for (long long i = 0; i < first; ++i) {
      const Token k = s_.expectToken("cell node count");
      const long long nodes = s_.toInt(k, "cell node count");
      if (nodes < 0 || nodes > 1000)
        s_.fail(k.line, "cell " + std::to_string(i) + " has a node count of " + std::to_string(nodes));
      VtkCell cell;
      cell.line = k.line;
      for (long long j = 0; j < nodes; ++j)
        cell.nodes.push_back(s_.expectInt("point index of cell " + std::to_string(i)));
      used += 1 + nodes;
      checkIndices(cell, i);
      grid_.cells.push_back(std::move(cell));
    }
    if (used != second)
      s_.fail(at.line, "CELLS announces a list of " + std::to_string(second) + " numbers, its cells hold " +
                           std::to_string(used));
  }

  void checkIndices(const VtkCell& cell, long long index) {
    for (long long n : cell.nodes)
      if (n < 0 || n >= static_cast<long long>(grid_.points.size()))
        s_.fail(cell.line, "cell " + std::to_string(index) + " refers to point " + std::to_string(n) +
                               ", out of range [0, " + std::to_string(grid_.points.size()) + ")" +
                               (grid_.points.empty() ? " (CELLS before POINTS?)" : ""));
  }

  // Values of one array: stored when it may be a region tag array, else only counted.
  void readValues(VtkArray& array, long long tuples, bool store) {
    const long long total = product(tuples, array.components, array.line, "array '" + array.name + "'");
    for (long long i = 0; i < total; ++i) {
      const Token t = s_.expectToken("values of array '" + array.name + "'");
      if (!store) continue;
      array.values.push_back(s_.toDouble(t, "value of array '" + array.name + "'"));
      if (i % array.components == 0) array.lines.push_back(t.line);
    }
  }

  bool wanted(const VtkArray& array) const {
    if (attributes_ == &grid_.cellArrays)
      return options_.cellTags.empty() ? (array.integerType && array.components == 1)
                                       : array.name == options_.cellTags;
    return !options_.pointTags.empty() && array.name == options_.pointTags;
  }

  void requireAttributes(const Token& at) {
    if (!attributes_) s_.fail(at.line, printableText(at.text) + " outside CELL_DATA or POINT_DATA");
  }

  void readAttribute(const std::string& key, const Token& at) {
    if (key == "LOOKUP_TABLE") {  // a colour table: name size, then 4 values per entry
      s_.expectToken("lookup table name");
      const long long n = count("lookup table size");
      const long long values = product(n, 4, at.line, "lookup table");
      for (long long i = 0; i < values; ++i) s_.expectToken("lookup table values");
      return;
    }
    requireAttributes(at);
    VtkArray array;
    array.line = at.line;
    array.name = std::string(s_.expectToken("array name").text);
    if (key == "SCALARS") {
      const std::string type(s_.expectToken("data type").text);
      array.integerType = isIntegerType(type);
      if (auto n = s_.peekToken(); n && n->line == at.line)
        array.components = static_cast<int>(
            s_.toIntIn(s_.expectToken("number of components"), "number of components", 1, 4));
      if (array.components < 1 || array.components > 4)
        s_.fail(at.line, "SCALARS must have 1 to 4 components");
      if (auto n = s_.peekToken(); n && upper(n->text) == "LOOKUP_TABLE") {
        s_.nextToken();
        s_.expectToken("lookup table name");
      }
    } else if (key == "COLOR_SCALARS") {
      array.components = smallCount("number of colour components", 1000);
    } else if (key == "TEXTURE_COORDINATES") {
      array.components = smallCount("texture dimension", 1000);
      s_.expectToken("data type");
    } else {
      array.components = key == "TENSORS" ? 9 : 3;
      s_.expectToken("data type");
    }
    if (array.components < 1 || array.components > 1000)
      s_.fail(at.line, "bad number of components for '" + array.name + "'");
    readValues(array, attributeCount_, wanted(array));
    attributes_->push_back(std::move(array));
  }

  void readField(const Token& at) {
    s_.expectToken("field name");
    const long long arrays = count("number of field arrays");
    for (long long a = 0; a < arrays; ++a) {
      const Token name = s_.expectToken("field array name");
      VtkArray array;
      array.name = std::string(name.text);
      array.line = name.line;
      array.components = smallCount("number of components", 1000);
      if (array.components < 1 || array.components > 1000)
        s_.fail(name.line, "bad number of components for '" + array.name + "'");
      const long long tuples = count("number of tuples");
      const std::string type(s_.expectToken("data type").text);
      array.integerType = isIntegerType(type);
      const bool store = attributes_ && tuples == attributeCount_ && wanted(array);
      readValues(array, tuples, store);
      // A FIELD before CELL_DATA/POINT_DATA holds data-set values (time, cycle): dropped.
      if (attributes_ && tuples == attributeCount_) attributes_->push_back(std::move(array));
    }
    (void)at;
  }

  void skipMetadata() {
    // Information keys written by VTK 9 after arrays: skipped up to the next section.
    while (auto t = s_.peekToken()) {
      if (isSectionKeyword(upper(t->text)) && upper(t->text) != "METADATA") return;
      s_.nextToken();
    }
  }

  TextScanner s_;
  const VtkReadOptions& options_;
  int version_;
  VtkGrid grid_;
  std::vector<VtkArray>* attributes_ = nullptr;
  long long attributeCount_ = 0;
  int attributeLine_ = 0;
};

}  // namespace

TetMesh parseVtkLegacy(std::string text, const std::string& sourceName, const VtkReadOptions& options) {
  // Lines 1 and 2 are free-form (version header, title, which may be empty): cut them off
  // by hand, then scan tokens from line 3.
  size_t pos = 0;
  std::string header[2];
  for (int i = 0; i < 2; ++i) {
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos)
      throw MeshError("file ends in its header (truncated?)", {sourceName, i + 1});
    header[i] = text.substr(pos, end - pos);
    pos = end + 1;
  }
  if (header[0].rfind("# vtk DataFile Version", 0) != 0)
    throw MeshError("not a legacy VTK file: the first line must be '# vtk DataFile Version x.y'",
                    {sourceName, 1});
  int version = 0;
  {
    const std::string v = header[0].substr(std::string("# vtk DataFile Version").size());
    const size_t digit = v.find_first_of("0123456789");
    if (digit != std::string::npos) version = v[digit] - '0';
  }
  TextScanner scanner(text.substr(pos), sourceName, 3);
  VtkGrid grid = LegacyParser(std::move(scanner), options, version).parse();
  return buildVtkMesh(grid, options);
}

}  // namespace sutura::mesh
