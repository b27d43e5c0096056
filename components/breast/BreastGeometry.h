#pragma once
// <BreastGeometry>: the pre-operative breast of the paper (§6) with its incisions, meshed
// in memory (BreastMeshGenerator.h), every region of docs/notation.md §2 tagged. The default
// scene needs no mesh file; a Gmsh mesh with the same region names can replace it.
//
//   <BreastGeometry name="breast" radius="0.09" truncation="0.02" alphaL="30" alphaR="30"
//                   resolution="6"/>
// resolutionLeft="12" (or "3") meshes the left half twice as fine (or coarse): non-matching
// cut faces from the generator.
#include "components/breast/BreastMeshGenerator.h"
#include "components/breast/IncisionFields.h"
#include "components/exporters/GeometryReport.h"
#include "framework/core/Component.h"
#include "framework/mechanics/MeshProvider.h"

namespace sutura {

class BreastGeometry : public Component, public MeshProvider, public GeometryReport {
 public:
  // Defaults: R = 9 cm, d = 2 cm give 1026 mL before incision, the macromastia volume
  // (~1000 mL, MRI study of 400 women, docs/materials.md); base diameter 17.5 cm, projection 7 cm.
  Data<double> radius{this, "radius", 0.09, "Radius R of the sphere the breast is cut from", "m", Positive()};
  Data<double> truncation{
      this,
      "truncation",
      0.02,
      "Distance d from the sphere centre (0, -d, 0) to the trunk plane y = 0 (the breast is the part y >= 0)",
      "m",
      NonNegative()};
  breast::IncisionFields incision{this};

  void init() override;
  const TetMesh& mesh() const override { return mesh_; }
  std::string coarserMeshOverrides() const override { return incision.coarserOverrides(settingPath()); }
  const breast::BreastShape& shape() const { return shape_; }
  const breast::BreastMeshInfo& meshInfo() const { return info_; }
  // Exact volumes of BreastShape (pre-operative cap, incised, removed wedge) and the meshed
  // one, for metrics.json's "geometry".
  std::vector<ReportedQuantity> reportedQuantities() const override;

 private:
  breast::BreastShape shape_;
  breast::BreastMeshInfo info_;
  TetMesh mesh_;
};

}  // namespace sutura
