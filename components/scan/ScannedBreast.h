#pragma once
// <ScannedBreast>: the pre-operative breast of a patient from a 3-D surface scan (STL, OBJ or
// PLY, any unit), in the model frame of docs/model.md, meshed by the generator of
// <BreastGeometry> with the same regions and fields, so that a scene runs on a scan by
// replacing that one element:
//
//   <ScannedBreast name="breast" file="scan.stl" scale="0.001" nipple="88.6 35.8 879.8"
//                  chestPoint="120 -40 900" chestNormal="-0.49 0.87 0.10" up="-0.25 -0.25 0.94"
//                  alphaL="30" alphaR="30" resolution="6"/>
//
// The frame (ScanFrame.h): y along chestNormal (out of the chest), origin at the foot of the
// nipple on the chest plane, z along `up` made normal to y, x = y × z. The shape must be
// star-shaped about a centre (0, -d, 0) on the axis (d by a least-squares sphere fit of the
// scan in front of the chest, or `centreDepth`): every ray from the centre above the chest
// plane crosses the skin once. The skin radius along each ray is found by ray casting
// against the scan (SurfaceRays.h); the generator's meridian sections follow it
// (BreastShape::skinRadius). A scan that is crossed twice by a ray, that has a hole, that
// does not reach the chest plane, whose nipple mark is off the skin or whose unit looks
// wrong is an InputError saying where (the ray direction and the point, in the scan's own
// coordinates), never a folded mesh. So is a chest plane that cuts through the breast (scan
// points more than rimTolerance() behind it, inside the base by as much), and a hole found in
// the triangles themselves (a boundary loop other than the rim, clear of the chest plane),
// however small.
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "components/breast/BreastMeshGenerator.h"
#include "components/breast/IncisionFields.h"
#include "components/exporters/GeometryReport.h"
#include "components/exporters/SkinPointFields.h"
#include "components/exporters/StageOutputSource.h"
#include "components/scan/ScanFrame.h"
#include "components/scan/SurfaceDistance.h"
#include "components/scan/SurfaceRays.h"
#include "components/scan/SurfaceReader.h"
#include "components/scan/SurfaceTopology.h"
#include "components/scan/SurfaceWriter.h"
#include "framework/core/Component.h"
#include "framework/mechanics/MeshProvider.h"

namespace sutura {

class ScannedBreast : public Component,
                      public MeshProvider,
                      public GeometryReport,
                      public SkinPointFields,
                      public StageOutputSource {
 public:
  RequiredData<FilePath> file{
      this, "file", "Skin surface of the scan: binary or ASCII STL, OBJ or PLY (relative to the scene file)",
      NonEmpty()};
  Data<double> scale{this, "scale",
                     1.0,  "Factor from the scan's length unit to metres (0.001 for a scan in mm)",
                     "",   Positive()};
  RequiredData<Vec3> nipple{
      this, "nipple",
      "The nipple (apex A) on the scan, in the scan's coordinates and unit: the model's axis runs "
      "through it normal to the chest plane"};
  Data<Vec3> chestPoint{
      this, "chestPoint", Vec3::Zero(),
      "A point of the chest-wall plane (the model's trunk plane y = 0), scan coordinates. Give it "
      "with chestNormal; or give chestPoints instead; or neither: the plane is then fitted by least "
      "squares to the scan's rim (its longest boundary loop, where it was cut off at the chest)",
      ""};
  Data<Vec3> chestNormal{
      this, "chestNormal", Vec3::Zero(),
      "Normal of the chest-wall plane pointing out of the chest (the model's y axis), scan "
      "coordinates; with chestPoint (or chestPoints instead, or neither: fitted, turned towards the "
      "nipple)",
      ""};
  Data<std::vector<double>> chestPoints{
      this, "chestPoints", std::vector<double>{},
      "Points marked on the chest wall around the breast, scan coordinates and unit (x y z x y z "
      "...; at least 3, not on one line): the chest plane is their least-squares plane, its normal "
      "turned towards the nipple. Instead of chestPoint and chestNormal",
      ""};
  RequiredData<Vec3> up{
      this, "up",
      "The patient's up direction in the scan's coordinates (the model's z axis is its part "
      "within the chest plane)"};
  Data<double> centreDepth{
      this, "centreDepth", -1.0,
      "Depth d behind the chest plane of the centre (0, -d, 0) the skin is seen from (rays); "
      "-1 = automatic (least-squares sphere fit of the scan in front of the chest)",
      "m"};
  Data<double> nippleTolerance{
      this,
      "nippleTolerance",
      0.005,
      "How far the nipple mark may lie from the skin along the axis; within it the apex "
      "is snapped onto the skin, beyond it the scan is refused",
      "m",
      Positive()};
  breast::IncisionFields incision{this};  // as BreastGeometry's
  Data<std::vector<std::string>> surfaceFormats{
      this, "surfaceFormats", std::vector<std::string>{"stl"},
      "Formats of the skin written in the scan's frame and unit after every stage that a "
      "VtuExporter writes (breast_skin_scan, then <stage>_skin_scan; any of stl, ply (with the "
      "signed distance to the scan per vertex), obj; empty: none), to open over the scan"};

  ScannedBreast();
  ~ScannedBreast() override;
  void init() override;
  // "signedDistanceToScan", m: per node of the skin region, its distance to the nearest point
  // of the scan (components/scan/SurfaceDistance.h), > 0 outside the pre-operative skin, < 0
  // inside; 0 on every other node.
  // Where the nearest point is on the scan's open rim, the distance to that rim point, signed
  // by the side of the scan's last triangles there. Built on the first call (a second
  // bounding-volume tree), so that meshing alone does not pay for it.
  std::vector<SkinPointField> skinPointFields(const Vector& x) const override;
  // The skin in the scan's frame and unit after the stage (surfaceFormats), unless another
  // exporter wrote those files already (ScanSurfaceExporter.h: writeScanSkinFiles).
  void writeStageOutputs(const MechanicalState& state, RunContext& context) const override;
  // The chest plane of the scan (point, unit normal out of the chest), scan coordinates:
  // given, or fitted to the boundary of `surface`.
  std::pair<Vec3, Vec3> chestPlane(const scan::TriangleSurface& surface) const;
  const TetMesh& mesh() const override { return mesh_; }
  std::string coarserMeshOverrides() const override { return incision.coarserOverrides(settingPath()); }
  const breast::BreastShape& shape() const { return shape_; }
  const breast::BreastMeshInfo& meshInfo() const { return info_; }
  const scan::ScanFrame& frame() const { return frame_; }
  // The skin's distance from the centre along the unit direction u (model frame, m): the
  // radial profile the mesh follows. Throws (a message naming the direction and the points)
  // when the ray crosses the skin more than once in front of the chest.
  double skinRadius(const Vec3& u) const;
  // Volumes between the scan and the chest plane by quadrature over the rays from the centre
  // (before incision, and over the kept range of phi), for metrics.json's "geometry".
  double preoperativeVolume() const { return preoperativeVolume_; }
  double incisedVolume() const { return incisedVolume_; }
  std::vector<ReportedQuantity> reportedQuantities() const override;
  // m: how far the scan's rim may end above the chest plane (it is pulled onto it), how far
  // behind the plane and inside the breast's base a scan point may lie, and how far above the
  // plane a boundary loop must lie to be a hole: max(2 mm, 2% of the fitted radius).
  double rimTolerance() const;

 private:
  std::vector<scan::SurfaceFormat> surfaceFormats_;  // surfaceFormats, parsed by init()
  void checkUnits(const std::vector<Vec3>& model);
  void fitCentre(const std::vector<Vec3>& model);
  double rimElevation(double phi) const;
  void checkRays();
  void checkHoles(const std::vector<scan::BoundaryLoop>& loops) const;
  void checkChestCrossing() const;
  double rimRadius(double phi) const;
  double raysVolume(double phiStart, double phiEnd) const;
  std::string scanPoint(const Vec3& model) const;

  scan::ScanFrame frame_;
  std::unique_ptr<scan::SurfaceRays> rays_;
  mutable std::once_flag distanceBuilt_;
  mutable std::unique_ptr<scan::SurfaceDistance> distance_;  // model frame, m
  mutable double outward_ = 1;                               // +1 when the scan's triangles face outward
  double depth_ = 0, nominalRadius_ = 0, mergeDistance_ = 0;
  std::vector<double> rimRadii_;  // m: the base's radius at the checked meridians (checkRays)
  double preoperativeVolume_ = 0, incisedVolume_ = 0;
  breast::BreastShape shape_;
  breast::BreastMeshInfo info_;
  TetMesh mesh_;
};

}  // namespace sutura
