#pragma once
// What the two VTK readers (legacy .vtk, XML .vtu) find in an unstructured grid, and how
// it becomes a TetMesh: VTK_TETRA cells make the mesh; an integer cell array tags cells
// with regions (tetrahedra -> Volume, triangles -> Surface, lines -> Curve, vertices ->
// Points), an integer point array tags nodes (Points regions). Tag 0 means "in no
// region". A region is named "<kind>_<tag>" ("volume_1", "surface_3", "points_2") unless
// `regionNames` names the tag.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

struct VtkReadOptions {
  // Name of the cell array of region tags; "" takes the first integer cell array, if any.
  std::string cellTags;
  // Name of the point array of region tags; "" reads none.
  std::string pointTags;
  // Region names by tag value (any kind).
  std::map<long long, std::string> regionNames;
};

struct VtkCell {
  int type = 0;                  // VTK cell type code
  std::vector<long long> nodes;  // point indices
  int line = 0;                  // where the cell was read
};

struct VtkArray {
  std::string name;
  bool integerType = false;  // declared with an integer type
  int components = 1;
  std::vector<double> values;       // tuples, component-major inside a tuple
  std::vector<long long> integers;  // instead of values, for arrays read as integers (cells)
  std::vector<int> lines;           // line of each tuple
  int line = 0;                     // where the array starts
};

struct VtkGrid {
  std::string file;
  std::vector<Vec3> points;
  std::vector<int> pointLines;
  std::vector<VtkCell> cells;
  std::vector<VtkArray> cellArrays, pointArrays;
  int lastLine = 1;
};

// Builds the mesh (MeshBuilder's checks: unknown nodes, inverted or degenerate
// tetrahedra, no tetrahedra; all MeshError with file:line). Also an error: a cell type
// that is not a linear tetrahedron in the volume, a tagged lower-dimensional cell that is
// not a linear triangle, line or vertex, a tag array that is missing (the message lists
// the arrays of the file), has several components, the wrong length or non-integer values.
TetMesh buildVtkMesh(const VtkGrid& grid, const VtkReadOptions& options);

// Name and dimension of a VTK cell type ("tetra", 3), or nullptr name for unknown codes.
struct VtkCellType {
  const char* name = nullptr;
  int dim = -1;
  int nodes = -1;  // -1: variable
};
VtkCellType vtkCellType(int code);

}  // namespace sutura::mesh
