#pragma once
// <VtkLoader>: a tetrahedral mesh from a VTK unstructured grid, legacy .vtk or XML .vtu,
// ASCII (framework/mechanics/mesh/VtkReader.h). Regions come from an integer cell array
// (tetrahedra -> volume, triangles -> surface, lines -> curve, vertices -> points) and
// optionally an integer point array (node sets); tag 0 is "no region"; a tag's region is
// named "<kind>_<tag>" unless regionNames names it.
//
//   <VtkLoader name="breast" file="breast.vtu" cellTags="region" regionNames="1=breast 2=skin"/>
#include "components/loaders/MeshSource.h"

namespace sutura {

class VtkLoader : public MeshSource {
 public:
  RequiredData<FilePath> file{this, "file", "Legacy .vtk or XML .vtu file (relative to the scene file)",
                              NonEmpty()};
  Data<double> scaleField{this, "scale",   1.0, "Factor from the file's length unit to metres (0.001 for mm)",
                          "",   Positive()};
  Data<std::string> cellTags{
      this, "cellTags", "",
      "Integer cell array of region tags (default: the file's first integer cell array, if any)"};
  Data<std::string> pointTags{this, "pointTags", "", "Integer point array of node-set tags (default: none)"};
  Data<std::vector<std::string>> regionNames{
      this, "regionNames", std::vector<std::string>{},
      "Names of tagged regions, as tag=name words, e.g. \"1=breast 2=skin\""};

  void init() override;
};

}  // namespace sutura
