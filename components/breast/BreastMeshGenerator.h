#pragma once
// The embedded breast mesh (no mesh file needed): a structured triangulation of the
// meridian half-section {ρ >= 0, y >= 0, ρ² + (y + d)² <= R²}, swept around the y axis
// over the kept range φ in [αR, 2π - αL] in `angularLayers` layers. Near the axis the
// layers are merged 2, 4, 8... at a time per lattice column (the column's circumferential
// step then stays near the meridian step), so that the tetrahedra at the axis are not
// slivers of one layer's angle; columns of different widths meet at 2:1 interfaces, where
// a swept triangle splits into 5 (one coarse node) or 4 (two coarse nodes) tetrahedra.
// Prisms are split into 3 tetrahedra by the rule of Dompierre et al. 1999 (each quadrilateral
// cut along the diagonal through its first node) with an order that is mirror invariant, so a
// mirror-symmetric shape gets a mirror-symmetric mesh; prisms touching the axis γ0 degenerate
// to a pyramid (2 tetrahedra) or one tetrahedron.
//
// Regions (names used by the scenes; symbols of docs/notation.md §2):
//   all (volume); skin ΓF, back ΓB, cutLeft ΓL, cutRight ΓR, chassaignac ΓC = back ∪
//   rearLeft ∪ rearRight, rearLeft ΓBL, rearRight ΓBR (surfaces; rear ones only with a
//   rear cut); axis γ0 (from A to the chest), sutureLeft γL, sutureRight γR (from A to
//   the rim), baseLineLeft, baseLineRight (cut face ∩ trunk plane, from the axis to the
//   rim), rearLineLeft, rearLineRight (cut face ∩ rear face, inner end to rim; only with
//   a rear cut), fold γD (the whole rim, from the right face round to the left face)
//   (curves, edges in chain order); apex A (points).
//
// Two resolutions (BreastShape::meridianSubdivisionsLeft = n/2 or 2n): the right and left
// halves of the kept range are each meshed as above at their own n (and their own automatic
// layers), and meet in one transition layer at the middle of the range where each triangle
// of the coarser section faces the 4 it splits into (cells split from their centroid); the
// cut faces and suture lines then have different node counts.
#include <string>
#include <utility>
#include <vector>

#include "components/breast/BreastShape.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura::breast {

// What the generator chose (automatic values, rounding to whole layers).
struct BreastMeshInfo {
  int meridianSubdivisions = 0;                       // n (of the right half where they differ)
  int meridianSubdivisionsLeft = 0;                   // n of the left half
  int angularLayers = 0;                              // φ layers of the outer (fine) columns
  int angularLayersRight = 0, angularLayersLeft = 0;  // of each half (two resolutions: their sum + 1)
  int axisLayers = 0;                                 // φ layers of the column next to the axis
  int coarseColumns = 0;                              // lattice columns with merged layers
  int rearLayersLeft = 0, rearLayersRight = 0;        // φ layers under each rear face
  double rearLeftDeg = 0, rearRightDeg = 0;           // rear sector angles as meshed
  double rearInnerRadius = 0;                         // m, as meshed (a meridian node radius)
  MeshQuality quality;
};

// Problems with a shape, as (field, message) pairs in the XML names of BreastGeometry;
// empty when the shape can be meshed.
std::vector<std::pair<std::string, std::string>> shapeProblems(const BreastShape& shape);

// Layers in φ chosen when shape.angularLayers == 0: the circumferential spacing at the
// rim (the base radius) matches the meridian spacing, rounded to a multiple of the widest merged
// layer near the axis (twice that for a mirror-symmetric shape, whose count is then even).
int automaticAngularLayers(const BreastShape& shape);

// Throws std::invalid_argument when shapeProblems() is not empty.
TetMesh generateBreastMesh(const BreastShape& shape, BreastMeshInfo* info = nullptr);

}  // namespace sutura::breast
