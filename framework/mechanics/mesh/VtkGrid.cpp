#include "framework/mechanics/mesh/VtkGrid.h"

#include <cmath>

#include "framework/base/Error.h"
#include "framework/mechanics/mesh/MeshBuilder.h"

namespace sutura::mesh {

VtkCellType vtkCellType(int code) {
  switch (code) {
    case 1:
      return {"vertex", 0, 1};
    case 2:
      return {"poly-vertex", 0, -1};
    case 3:
      return {"line", 1, 2};
    case 4:
      return {"poly-line", 1, -1};
    case 5:
      return {"triangle", 2, 3};
    case 6:
      return {"triangle strip", 2, -1};
    case 7:
      return {"polygon", 2, -1};
    case 8:
      return {"pixel", 2, 4};
    case 9:
      return {"quad", 2, 4};
    case 10:
      return {"tetra", 3, 4};
    case 11:
      return {"voxel", 3, 8};
    case 12:
      return {"hexahedron", 3, 8};
    case 13:
      return {"wedge", 3, 6};
    case 14:
      return {"pyramid", 3, 5};
    case 21:
      return {"quadratic edge", 1, 3};
    case 22:
      return {"quadratic triangle", 2, 6};
    case 23:
      return {"quadratic quad", 2, 8};
    case 24:
      return {"quadratic tetra", 3, 10};
    case 25:
      return {"quadratic hexahedron", 3, 20};
    case 42:
      return {"polyhedron", 3, -1};
    default:
      return {};
  }
}

namespace {

const char* kindWord(int dim) { return regionKindName(regionKindOfDimension(dim)); }

std::string arrayList(const std::vector<VtkArray>& arrays) {
  if (arrays.empty()) return "the file has none";
  std::string s = "the file has ";
  for (size_t i = 0; i < arrays.size(); ++i) s += (i ? ", '" : "'") + arrays[i].name + "'";
  return s;
}

// The tag array `name` (or the first integer array when `name` is empty and `any`),
// checked: one component, `count` tuples, integer values. nullptr when none is wanted.
const VtkArray* tagArray(const VtkGrid& grid, const std::vector<VtkArray>& arrays, const std::string& name,
                         bool any, size_t count, const char* where, const char* field) {
  const VtkArray* found = nullptr;
  if (name.empty()) {
    if (!any) return nullptr;
    for (const auto& a : arrays)
      if (a.integerType && a.components == 1) {
        found = &a;
        break;
      }
    if (!found) return nullptr;
  } else {
    for (const auto& a : arrays)
      if (a.name == name) found = &a;
    if (!found)
      throw MeshError(std::string("no ") + where + " array named '" + name + "'; " + arrayList(arrays),
                      {grid.file, 0}, {}, field);
  }
  if (found->components != 1)
    throw MeshError(std::string(where) + " array '" + found->name + "' has " +
                        std::to_string(found->components) + " components; region tags need 1",
                    {grid.file, found->line}, {}, field);
  if (found->values.size() != count)
    throw MeshError(std::string(where) + " array '" + found->name + "' has " +
                        std::to_string(found->values.size()) + " values for " + std::to_string(count) +
                        (where[0] == 'c' ? " cells" : " points"),
                    {grid.file, found->line}, {}, field);
  for (size_t i = 0; i < found->values.size(); ++i) {
    const double v = found->values[i];
    if (v != std::floor(v) || std::abs(v) > 1e15)
      throw MeshError(std::string(where) + " array '" + found->name + "': value " + std::to_string(v) +
                          " (entry " + std::to_string(i) + ") is not an integer tag",
                      {grid.file, i < found->lines.size() ? found->lines[i] : found->line}, {}, field);
  }
  return found;
}

}  // namespace

TetMesh buildVtkMesh(const VtkGrid& grid, const VtkReadOptions& options) {
  MeshBuilder builder(grid.file);
  for (size_t i = 0; i < grid.points.size(); ++i)
    builder.addNode(static_cast<long long>(i), grid.points[i],
                    i < grid.pointLines.size() ? grid.pointLines[i] : 0);
  const VtkArray* cellTags =
      tagArray(grid, grid.cellArrays, options.cellTags, true, grid.cells.size(), "cell", "cellTags");
  const VtkArray* pointTags =
      tagArray(grid, grid.pointArrays, options.pointTags, false, grid.points.size(), "point", "pointTags");
  auto regionName = [&](long long tag, int dim) {
    auto it = options.regionNames.find(tag);
    return it != options.regionNames.end() ? it->second
                                           : std::string(kindWord(dim)) + "_" + std::to_string(tag);
  };
  const int tagLine = cellTags ? cellTags->line : 0;
  for (size_t c = 0; c < grid.cells.size(); ++c) {
    const VtkCell& cell = grid.cells[c];
    const VtkCellType type = vtkCellType(cell.type);
    if (!type.name)
      throw MeshError("cell " + std::to_string(c) + " has unknown VTK cell type " + std::to_string(cell.type),
                      {grid.file, cell.line});
    if (type.nodes >= 0 && static_cast<int>(cell.nodes.size()) != type.nodes)
      throw MeshError("cell " + std::to_string(c) + " (" + type.name + ") has " +
                          std::to_string(cell.nodes.size()) + " nodes, expected " +
                          std::to_string(type.nodes),
                      {grid.file, cell.line});
    const long long tag = cellTags ? static_cast<long long>(cellTags->values[c]) : 0;
    const int set = tag != 0 ? builder.regionSet({builder.region(regionName(tag, type.dim),
                                                                 regionKindOfDimension(type.dim), tagLine)})
                             : -1;
    if (type.dim == 3) {
      if (cell.type != 10)
        throw MeshError("cell " + std::to_string(c) + " is a VTK " + type.name +
                            ", which is not supported: sutura needs 4-node tetrahedra (VTK_TETRA, type 10)",
                        {grid.file, cell.line});
      builder.addTet(static_cast<long long>(c), {cell.nodes[0], cell.nodes[1], cell.nodes[2], cell.nodes[3]},
                     cell.line, set);
      continue;
    }
    if (set < 0) continue;  // untagged surface, curve and point cells are not needed
    if (cell.type != 1 && cell.type != 3 && cell.type != 5)
      throw MeshError("cell " + std::to_string(c) + " (" + type.name + ") is tagged " + std::to_string(tag) +
                          ": region cells must be triangles, lines or vertices",
                      {grid.file, cell.line});
    std::array<long long, 3> v{0, 0, 0};
    for (size_t k = 0; k < cell.nodes.size(); ++k) v[k] = cell.nodes[k];
    builder.addCell(static_cast<long long>(c), type.dim, v, cell.line, set);
  }
  if (pointTags)
    for (size_t i = 0; i < grid.points.size(); ++i) {
      const long long tag = static_cast<long long>(pointTags->values[i]);
      if (tag == 0) continue;
      const int line = i < pointTags->lines.size() ? pointTags->lines[i] : pointTags->line;
      builder.addNodeToRegion(static_cast<long long>(i),
                              builder.region(regionName(tag, 0), RegionKind::Points, line));
    }
  return builder.build(grid.lastLine);
}

}  // namespace sutura::mesh
