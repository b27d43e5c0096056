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
  Data<double> alphaL{
      this,
      "alphaL",
      30.0,
      "Left angle of the frontal wedge: the left cut face is the half-plane at phi = -alphaL (phi measured around "
      "the y axis from -z, positive towards -x, the right of the frontal picture)",
      "deg",
      InRange(0, 120)};
  Data<double> alphaR{this,  "alphaR",
                      30.0,  "Right angle of the frontal wedge: the right cut face is at phi = +alphaR",
                      "deg", InRange(0, 120)};
  Data<int> resolution{
      this,
      "resolution",
      6,
      "Element layers along each side of the meridian section (axis, base, skin arc); ~n^2 * layers tetrahedra",
      "",
      InRange(2, 200)};
  Data<int> resolutionLeft{
      this,
      "resolutionLeft",
      0,
      "Meridian layers of the left half (phi beyond the middle of the kept range, the left cut face's side): "
      "resolution / 2 or 2 resolution mesh the two halves differently, so the cut faces and suture lines have "
      "different node counts (each half gets its own automatic angularLayers; they meet in one transition layer "
      "at the middle of the range). 0 = resolution",
      "",
      InRange(0, 200)};
  Data<int> angularLayers{
      this,
      "angularLayers",
      0,
      "Element layers in phi over the kept range; 0 = automatic (circumferential spacing at the rim "
      "equal to the meridian spacing). Near the axis 2, 4, 8... layers are merged into one where the count allows "
      "(divisible by them, and by twice them for a mirror-symmetric shape), so the tetrahedra at the axis keep a "
      "wide angle",
      "",
      InRange(0, 2000)};
  Data<double> rearAngleLeft{
      this,
      "rearAngleLeft",
      0.0,
      "Rear incision, left: the base is cut free from the trunk over phi in [-alphaL - rearAngleLeft, -alphaL] "
      "(region rearLeft, sutured onto the trunk plane instead of fixed); 0 = no rear cut on this side",
      "deg",
      NonNegative()};
  Data<double> rearAngleRight{
      this,
      "rearAngleRight",
      0.0,
      "Rear incision, right: base cut free over phi in [alphaR, alphaR + rearAngleRight] (region rearRight)",
      "deg",
      NonNegative()};
  Data<double> rearInnerRadius{
      this,
      "rearInnerRadius",
      0.0,
      "The rear slit runs from the rim inward to this distance from the axis (0: up to the axis; rounded up to a "
      "meridian node)",
      "m",
      NonNegative()};
  Data<double> perturbation{
      this,
      "perturbation",
      0.0,
      "Moves the meridian nodes by up to this fraction of a meridian step, growing from 0 at the right cut face to "
      "full at the left one, so that the two cut faces (and suture lines) have non-matching meshes",
      "",
      InRange(0, 0.25)};
  Data<int> seed{this, "seed", 1, "Seed of the perturbation", "", NonNegative()};

  void init() override;
  const TetMesh& mesh() const override { return mesh_; }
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
