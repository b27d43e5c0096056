// VTK XML unstructured grids (.vtu) with ASCII data arrays.
#include <tinyxml2.h>

#include <algorithm>
#include <cstring>

#include "framework/mechanics/mesh/TextScanner.h"
#include "framework/mechanics/mesh/VtkReader.h"

namespace sutura::mesh {
namespace {

using tinyxml2::XMLElement;

bool isIntegerType(const char* type) {
  return type && (std::strncmp(type, "Int", 3) == 0 || std::strncmp(type, "UInt", 4) == 0);
}

class VtuParser {
 public:
  VtuParser(const std::string& file, const VtkReadOptions& options) : file_(file), options_(options) {
    grid_.file = file;
  }

  VtkGrid parse(const std::string& text) {
    lastLine_ = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
      fail(doc.ErrorLineNum(),
           std::string("malformed XML: ") + (doc.ErrorStr() ? doc.ErrorStr() : "parse error"));
    const XMLElement* root = doc.RootElement();
    if (!root || std::strcmp(root->Name(), "VTKFile") != 0)
      fail(root ? root->GetLineNum() : 1, "not a VTK XML file: the root element must be <VTKFile>");
    const char* type = root->Attribute("type");
    if (!type || std::strcmp(type, "UnstructuredGrid") != 0)
      fail(root->GetLineNum(), std::string("VTK file type '") + (type ? type : "") +
                                   "' is not supported; an UnstructuredGrid (.vtu) is needed");
    if (const char* compressor = root->Attribute("compressor"))
      fail(root->GetLineNum(),
           std::string("compressed VTU files (") + compressor + ") are not supported; save with ASCII data");
    const XMLElement* ug = root->FirstChildElement("UnstructuredGrid");
    if (!ug) fail(root->GetLineNum(), "no <UnstructuredGrid> element");
    const XMLElement* piece = ug->FirstChildElement("Piece");
    if (!piece) fail(ug->GetLineNum(), "no <Piece> element");
    if (piece->NextSiblingElement("Piece"))
      fail(piece->NextSiblingElement("Piece")->GetLineNum(), "several <Piece> elements are not supported");
    const long long nPoints = countAttribute(piece, "NumberOfPoints"),
                    nCells = countAttribute(piece, "NumberOfCells");

    const XMLElement* points = piece->FirstChildElement("Points");
    if (!points) fail(piece->GetLineNum(), "no <Points> element");
    const XMLElement* pa = points->FirstChildElement("DataArray");
    if (!pa) fail(points->GetLineNum(), "<Points> holds no <DataArray>");
    {
      VtkArray coords = readArray(pa, nPoints, true, 3);
      for (long long i = 0; i < nPoints; ++i) {
        grid_.points.emplace_back(coords.values[3 * i], coords.values[3 * i + 1], coords.values[3 * i + 2]);
        grid_.pointLines.push_back(coords.lines[i]);
      }
    }

    const XMLElement* cells = piece->FirstChildElement("Cells");
    if (!cells) fail(piece->GetLineNum(), "no <Cells> element");
    const XMLElement *conn = nullptr, *offs = nullptr, *types = nullptr;
    for (const XMLElement* a = cells->FirstChildElement("DataArray"); a;
         a = a->NextSiblingElement("DataArray")) {
      const char* name = a->Attribute("Name");
      if (!name) continue;
      if (!std::strcmp(name, "connectivity"))
        conn = a;
      else if (!std::strcmp(name, "offsets"))
        offs = a;
      else if (!std::strcmp(name, "types"))
        types = a;
    }
    if (!conn || !offs || !types)
      fail(cells->GetLineNum(), "<Cells> needs the DataArrays 'connectivity', 'offsets' and 'types'");
    // Indices, offsets and cell types are integers: read as integers (1.9 is an error, not 1).
    const VtkArray offsets = readArray(offs, nCells, true, 1, true);
    const VtkArray typeCodes = readArray(types, nCells, true, 1, true);
    const VtkArray connectivity = readArray(conn, -1, true, 1, true);
    const long long connectivitySize = static_cast<long long>(connectivity.integers.size());
    long long begin = 0;
    for (long long c = 0; c < nCells; ++c) {
      const long long end = offsets.integers[c];
      if (end < begin || end > connectivitySize)
        fail(offsets.lines[c], "offset " + std::to_string(end) + " of cell " + std::to_string(c) +
                                   " is out of range [" + std::to_string(begin) + ", " +
                                   std::to_string(connectivitySize) + "]");
      VtkCell cell;
      const long long type = typeCodes.integers[c];
      if (type < 0 || type > 255)
        fail(typeCodes.lines[c], "cell type " + std::to_string(type) + " of cell " + std::to_string(c) +
                                     " is out of range [0, 255]");
      cell.type = static_cast<int>(type);
      cell.line = begin < end ? connectivity.lines[begin] : offsets.lines[c];
      for (long long k = begin; k < end; ++k) {
        const long long n = connectivity.integers[k];
        if (n < 0 || n >= nPoints)
          fail(connectivity.lines[k], "cell " + std::to_string(c) + " refers to point " + std::to_string(n) +
                                          ", out of range [0, " + std::to_string(nPoints) + ")");
        cell.nodes.push_back(n);
      }
      grid_.cells.push_back(std::move(cell));
      begin = end;
    }
    if (begin != connectivitySize)
      fail(conn->GetLineNum(), "connectivity has " + std::to_string(connectivitySize) +
                                   " entries, the offsets use " + std::to_string(begin));

    readAttributes(piece->FirstChildElement("CellData"), nCells, grid_.cellArrays, true);
    readAttributes(piece->FirstChildElement("PointData"), nPoints, grid_.pointArrays, false);
    grid_.lastLine = piece->GetLineNum();
    return std::move(grid_);
  }

 private:
  // Line 0 (tinyxml2 at end of input): the end of the file.
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw MeshError(message, {file_, line > 0 ? line : lastLine_});
  }

  long long countAttribute(const XMLElement* e, const char* name) {
    const char* text = e->Attribute(name);
    if (!text) fail(e->GetLineNum(), std::string("<") + e->Name() + "> has no " + name + " attribute");
    TextScanner s(text, file_, e->GetLineNum());
    const long long n = s.expectInt(name);
    if (n < 0 || !s.atEnd()) fail(e->GetLineNum(), std::string(name) + " must be one non-negative integer");
    return n;
  }

  // The values of a DataArray: `tuples` tuples (-1: any number) of `components` numbers
  // (the NumberOfComponents attribute, when given, must agree unless components is 0).
  VtkArray readArray(const XMLElement* e, long long tuples, bool store, int components,
                     bool integers = false) {
    VtkArray a;
    a.line = e->GetLineNum();
    a.name = e->Attribute("Name") ? e->Attribute("Name") : "";
    a.integerType = isIntegerType(e->Attribute("type"));
    const char* format = e->Attribute("format");
    if (!format || std::strcmp(format, "ascii") != 0)
      fail(a.line, "DataArray '" + a.name + "' has format '" + (format ? format : "") +
                       "': only format=\"ascii\" is supported (save the file with ASCII data)");
    int declared = 1;
    if (const char* nc = e->Attribute("NumberOfComponents")) {
      TextScanner s(nc, file_, a.line);
      declared =
          static_cast<int>(s.toIntIn(s.expectToken("NumberOfComponents"), "NumberOfComponents", 1, 1000));
    }
    if (components > 0 && declared != components)
      fail(a.line, "DataArray '" + a.name + "' has " + std::to_string(declared) + " components, expected " +
                       std::to_string(components));
    a.components = declared;
    // The text's first line: tinyxml2 records the line where the text node starts.
    const tinyxml2::XMLNode* child = e->FirstChild();
    const tinyxml2::XMLText* textNode = child ? child->ToText() : nullptr;
    // tinyxml2 gives the line of the text's first non-blank character but keeps the blank
    // lines before it in the value: count back over them.
    const char* value = textNode && textNode->Value() ? textNode->Value() : "";
    int firstLine = textNode ? textNode->GetLineNum() : a.line;
    for (const char* c = value; *c == ' ' || *c == '\t' || *c == '\r' || *c == '\n'; ++c)
      if (*c == '\n') --firstLine;
    TextScanner s(value, file_, firstLine);
    long long expected = -1;  // tuples x components, checked for overflow
    if (tuples >= 0 && __builtin_mul_overflow(tuples, static_cast<long long>(a.components), &expected))
      fail(a.line, "DataArray '" + a.name + "': " + std::to_string(tuples) + " tuples of " +
                       std::to_string(a.components) + " components is more than any file holds");
    long long index = 0;
    while (auto t = s.nextToken()) {
      if (store && integers) {
        a.integers.push_back(s.toInt(*t, "value of DataArray '" + a.name + "'"));
        if (index % a.components == 0) a.lines.push_back(t->line);
      } else if (store) {
        a.values.push_back(s.toDouble(*t, "value of DataArray '" + a.name + "'"));
        if (index % a.components == 0) a.lines.push_back(t->line);
      }
      ++index;
      if (tuples >= 0 && index > expected)
        fail(t->line,
             "DataArray '" + a.name + "' has more than the " + std::to_string(expected) + " values expected");
    }
    if (index % a.components != 0)
      fail(s.line(), "DataArray '" + a.name + "' has " + std::to_string(index) +
                         " values, not a multiple of its " + std::to_string(a.components) + " components");
    if (tuples >= 0 && index != expected)
      fail(s.line(), "DataArray '" + a.name + "' ends after " + std::to_string(index) + " values, " +
                         std::to_string(expected) + " expected (truncated?)");
    return a;
  }

  void readAttributes(const XMLElement* data, long long count, std::vector<VtkArray>& out, bool cellData) {
    if (!data) return;
    for (const XMLElement* e = data->FirstChildElement("DataArray"); e;
         e = e->NextSiblingElement("DataArray")) {
      const std::string name = e->Attribute("Name") ? e->Attribute("Name") : "";
      const bool integer = isIntegerType(e->Attribute("type"));
      int components = 1;
      e->QueryIntAttribute("NumberOfComponents", &components);
      const bool wanted =
          cellData ? (options_.cellTags.empty() ? integer && components == 1 : name == options_.cellTags)
                   : (!options_.pointTags.empty() && name == options_.pointTags);
      if (!wanted) {
        VtkArray skipped;
        skipped.name = name;
        skipped.integerType = integer;
        skipped.components = components;
        skipped.line = e->GetLineNum();
        out.push_back(std::move(skipped));
        continue;
      }
      out.push_back(readArray(e, count, true, 0));
    }
  }

  std::string file_;
  int lastLine_ = 1;
  const VtkReadOptions& options_;
  VtkGrid grid_;
};

}  // namespace

TetMesh parseVtu(const std::string& text, const std::string& sourceName, const VtkReadOptions& options) {
  VtkGrid grid = VtuParser(sourceName, options).parse(text);
  return buildVtkMesh(grid, options);
}

TetMesh readVtk(const std::string& path, const VtkReadOptions& options) {
  std::string text = TextScanner::readText(path);
  const bool xml = path.size() >= 4 && path.compare(path.size() - 4, 4, ".vtu") == 0;
  return xml ? parseVtu(text, path, options) : parseVtkLegacy(std::move(text), path, options);
}

}  // namespace sutura::mesh
