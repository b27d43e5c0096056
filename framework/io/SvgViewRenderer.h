#pragma once
// Renders a triangulated surface as an SVG picture seen from one direction, like the
// paper's frontal and lateral figures: painter's algorithm (far triangles first), Lambert
// shading, an optional per-triangle colour map with its legend, polylines drawn on top
// (suture lines), a scale bar in mm and a title. Pure: returns SVG text.
#include <array>
#include <string>
#include <vector>

#include "framework/base/Types.h"

namespace sutura {

// A viewing direction. `forward` points from the eye into the scene; `up` is projected
// to the picture's vertical. The picture's horizontal is forward × up (right-handed).
struct SvgView {
  std::string name;
  Vec3 forward = Vec3(0, -1, 0);
  Vec3 up = Vec3(0, 0, 1);
  // Facing the patient, looking along −y toward the chest: +z up, the patient's −x to the right.
  static SvgView frontal() { return SvgView{"frontal", Vec3(0, -1, 0), Vec3(0, 0, 1)}; }
  // From the patient's side, looking along +x: +z up, the chest (−y) to the right.
  static SvgView lateral() { return SvgView{"lateral", Vec3(1, 0, 0), Vec3(0, 0, 1)}; }
};

struct SvgPolyline {
  std::vector<Vec3> points;  // m
  std::string colour = "#c0142a";
  double widthPx = 2.5;
  std::string label;  // shown in the legend when not empty
};

struct SvgRenderOptions {
  int widthPx = 640, heightPx = 640;
  std::string title;
  std::string warning;  // drawn in red under the title, wrapped to the width ("NOT CONVERGED: reason":
                        // the words before ": " bold on the first line, the reason below)
  std::string baseColour = "#e9b99a";  // surface colour without a colour map
  // Light direction in picture coordinates (right, up, toward the viewer): upper left, in front.
  Vec3 light = Vec3(-0.35, 0.45, 0.82);
  double ambient = 0.22;       // fraction of the colour lit whatever the normal
  bool drawEdges = true;       // thin darker triangle outlines, to see the mesh
  bool cullBackFaces = false;  // for closed, outward-oriented surfaces only
  // Optional colour map: one value per triangle (empty = base colour). The range is the
  // values' min and max unless colourMin < colourMax.
  std::vector<double> triangleValues;
  std::string colourLabel;  // legend caption, e.g. "skin stretch"
  double colourMin = 0, colourMax = 0;
  // Pixels per metre; 0 = fit the surface and polylines in the picture. Give the same
  // value to pictures that must be compared at the same scale.
  double pixelsPerMetre = 0;
};

// Throws InputError for an index out of range, a non-finite coordinate, a colour map of
// the wrong size or a zero viewing direction.
// `text` cut at spaces into lines of at most `maxChars` characters (longer words cut), at
// most `maxLines` lines (0: any; the last one then ends in "..."). For SVG text, which does
// not wrap by itself.
std::vector<std::string> wrapSvgText(const std::string& text, std::size_t maxChars, std::size_t maxLines = 0);

std::string renderSvgView(const Eigen::Matrix3Xd& points, const std::vector<std::array<int, 3>>& triangles,
                          const SvgView& view, const std::vector<SvgPolyline>& polylines,
                          const SvgRenderOptions& options = {});

// The scale bar's length (m) for a drawing `extentMetres` wide: 1, 2 or 5 × 10^k mm,
// the largest not above a quarter of the extent. Exposed for tests.
double niceScaleBarLength(double extentMetres);

// The triangle order the painter draws (far to near along view.forward), ties by index.
std::vector<int> paintersOrder(const Eigen::Matrix3Xd& points,
                               const std::vector<std::array<int, 3>>& triangles, const SvgView& view);

}  // namespace sutura
