#pragma once
// <BoxGenerator>: a structured tetrahedral box or beam (framework/mechanics/mesh/BoxMesh.h
// for the tetrahedra and the regions: "all", "boundary", the faces "xmin" ... "zmax", the
// edges "xmin_ymin" ... and the corners "xmin_ymin_zmin" ...).
//
//   <BoxGenerator name="beam" size="0.1 0.01 0.01" divisions="20 2 2"/>
#include "components/loaders/MeshSource.h"

namespace sutura {

class BoxGenerator : public MeshSource {
 public:
  Data<Vec3> size{this, "size", Vec3(1.0, 1.0, 1.0), "Side lengths along x, y and z", "m", Positive()};
  Data<Vec3> origin{this, "origin", Vec3::Zero(), "Corner of smallest coordinates", "m"};
  Data<std::vector<int>> divisions{this,
                                   "divisions",
                                   std::vector<int>{1, 1, 1},
                                   "Cells along x, y and z (each cell is split into 6 tetrahedra)",
                                   "",
                                   Length(3) & AtLeast(1)};

  void init() override;
  // Grid sequencing: the same box with half the cells along each axis (rounded up); "" when
  // no axis has 4 cells or more (nothing coarser worth solving first).
  std::string coarserMeshOverrides() const override;
};

}  // namespace sutura
