#include "components/breast/BreastGeometry.h"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "framework/base/Progress.h"

namespace sutura {

void BreastGeometry::init() {
  shape_.radius = radius();
  shape_.truncation = truncation();
  incision.applyTo(shape_);
  if (auto problems = breast::shapeProblems(shape_); !problems.empty())
    fail(problems.front().first, problems.front().second);
  Progress::event(name(), "generating the mesh (resolution " + std::to_string(incision.resolution()) + ")");
  try {
    mesh_ = breast::generateBreastMesh(shape_, &info_);
  } catch (const std::invalid_argument& e) {
    fail(incision.angularLayers,
         e.what());  // the only limit shapeProblems() cannot see: too few layers for the rear sectors
  }

  char line[400];
  if (shape_.twoResolutions()) {
    std::snprintf(line, sizeof line,
                  "two resolutions: right half %d meridian x %d angular layers, left half %d x %d, and one "
                  "transition layer between them",
                  info_.meridianSubdivisions, info_.angularLayersRight, info_.meridianSubdivisionsLeft,
                  info_.angularLayersLeft);
    info(line);
  }
  std::snprintf(
      line, sizeof line,
      "%d nodes, %d tetrahedra (%d meridian x %d angular layers, %d next to the axis); volume %.1f mL (exact "
      "%.1f mL, before incision %.1f mL); min dihedral angle %.1f deg, max %.1f deg",
      mesh_.nodeCount(), mesh_.tetCount(), info_.meridianSubdivisions, info_.angularLayers, info_.axisLayers,
      mesh_.totalVolume() * 1e6, shape_.incisedVolume() * 1e6, shape_.capVolume() * 1e6,
      info_.quality.minDihedralDegrees, info_.quality.maxDihedralDegrees);
  info(line);
  if (shape_.hasRearCut()) {
    std::snprintf(
        line, sizeof line,
        "rear sectors (base cut free from the trunk, sliding on it): left %.1f deg (%d layers), right %.1f deg (%d layers), from the rim to %.4f m from the axis",
        info_.rearLeftDeg, info_.rearLayersLeft, info_.rearRightDeg, info_.rearLayersRight,
        info_.rearInnerRadius);
    info(line);
    // A one-layer sector has no nodes of its own: its nodes lie on the cut face or on the
    // fixed back's edge, so it releases nothing.
    for (auto [side, layers] :
         {std::pair{"Left", info_.rearLayersLeft}, std::pair{"Right", info_.rearLayersRight}})
      if (layers == 1)
        warn(
            std::string("the rear sector rearAngle") + side +
            " spans one angular layer: all its nodes lie on the cut face or on the fixed back, so it frees none; "
            "widen it or give more angularLayers (a sector needs at least 2 layers)");
  }
  if (info_.quality.minDihedralDegrees < 10 && shape_.twoResolutions())
    info(
        "some tetrahedra are flat (min dihedral angle below 10 deg): the transition layer between the two "
        "resolutions is two layers of the coarser half wide, thin next to the axis against the coarser triangles");
  else if (info_.quality.minDihedralDegrees < 10)
    warn(
        "some tetrahedra are flat (min dihedral angle below 10 deg). The tetrahedra along the axis have the angle of "
        "one layer next to the axis, where layers are merged only as far as angularLayers is divisible by 2, 4, 8... "
        "(twice that for a mirror-symmetric shape): give angularLayers=\"0\" (automatic) or a multiple of 16; a rear "
        "sector narrower than a layer makes a thin layer of its own: widen it or give more angularLayers");
}

std::vector<ReportedQuantity> BreastGeometry::reportedQuantities() const {
  const double cap = shape_.capVolume(), incised = shape_.incisedVolume();
  return {
      {"preoperativeVolume", cap, "m^3",
       "exact volume of the truncated sphere before incision, pi h^2 (3R - h) / 3"},
      {"incisedVolume", incised, "m^3",
       "exact volume kept after the frontal wedge incision (the rear cut removes nothing)"},
      {"removedVolume", cap - incised, "m^3",
       "exact volume of the removed frontal wedge: preoperative minus incised"},
      {"removedFraction", cap > 0 ? (cap - incised) / cap : 0.0, "",
       "removed volume over the preoperative volume"},
      {"meshVolume", mesh_.totalVolume(), "m^3",
       "volume of the generated mesh (incised; below incisedVolume by the chords of the skin arc)"},
  };
}

SUTURA_REGISTER_COMPONENT(
    BreastGeometry, "BreastGeometry", "loader",
    "Pre-operative breast (truncated sphere) with frontal wedge and optional rear incision, meshed in memory");

}  // namespace sutura
