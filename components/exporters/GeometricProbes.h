#pragma once
// Geometric measurements of a solved stage that know nothing of any one model: the caller
// names the regions (an apex point, suture curves, a skin surface) through fields.
// `x` is always a full position vector (3N, node-major) of the stage's rest mesh `rest`.
#include <array>
#include <optional>
#include <vector>

#include "framework/mechanics/TetMesh.h"

namespace sutura {

// Largest principal stretch of each triangle: sqrt of the largest eigenvalue of the surface
// right Cauchy-Green tensor C = F^T F (F maps the rest triangle's plane to the deformed one).
// 1 for a rigid motion. A degenerate rest triangle gives 1 (it carries no stretch).
std::vector<double> triangleMaxStretches(const TetMesh& rest, const Vector& x,
                                         const std::vector<std::array<int, 3>>& triangles);

struct CurveProbe {
  double restLength = 0;   // m, along the curve in the rest shape
  double length = 0;       // m, along the curve at x
  double chordLength = 0;  // m, between the two ends at x (0 for a closed curve)
  // Largest distance of a curve node from the straight line through its two ends, at x (m):
  // how far the curve is from straight. Empty for a closed curve or one that is not a chain.
  std::optional<double> maxChordDeviation;
  int nodeCount = 0;
};
// Throws MeshError when `curve` is not a Curve region.
CurveProbe probeCurve(const TetMesh& rest, const Vector& x, const Region& curve);

// Mean position of a region's nodes (a Points region of one node: that node).
Vec3 regionCentre(const Vector& x, const Region& region);

// Length of the diagonal of the bounding box of `x` (m): the size of the body, the scale
// for relative differences of positions.
double boundingDiagonal(const Vector& x);

}  // namespace sutura
