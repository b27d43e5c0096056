#pragma once
// VTK unstructured grids, ASCII: legacy .vtk files (versions 2 to 5.1, both CELLS
// layouts) and XML .vtu files (format="ascii" data arrays; one piece). Region tags come
// from an integer cell or point array (VtkGrid.h). Every problem is a MeshError with
// file:line: truncated data, counts that do not match, out-of-range point indices,
// unknown or unsupported cell types, no tetrahedra, inverted or degenerate tetrahedra,
// binary or appended data.
#include <string>

#include "framework/mechanics/mesh/VtkGrid.h"

namespace sutura::mesh {

// Chooses the format by extension: ".vtu" XML, anything else legacy.
TetMesh readVtk(const std::string& path, const VtkReadOptions& options = {});
TetMesh parseVtkLegacy(std::string text, const std::string& sourceName, const VtkReadOptions& options = {});
TetMesh parseVtu(const std::string& text, const std::string& sourceName, const VtkReadOptions& options = {});

}  // namespace sutura::mesh
