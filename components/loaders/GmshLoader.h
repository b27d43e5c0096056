#pragma once
// <GmshLoader>: a tetrahedral mesh from a Gmsh MSH file (ASCII, format 4.1 or 2.2), its
// physical groups as named regions (framework/mechanics/mesh/GmshReader.h).
//
//   <GmshLoader name="breast" file="meshes/breast.msh" scale="0.001"/>   <!-- file in mm -->
#include "components/loaders/MeshSource.h"

namespace sutura {

class GmshLoader : public MeshSource {
 public:
  RequiredData<FilePath> file{this, "file", "MSH file (relative to the scene file)", NonEmpty()};
  Data<double> scaleField{this, "scale",   1.0, "Factor from the file's length unit to metres (0.001 for mm)",
                          "",   Positive()};

  void init() override;
};

}  // namespace sutura
