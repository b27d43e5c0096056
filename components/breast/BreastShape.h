#pragma once
// The pre-operative breast of the paper (§6) in the coordinates of docs/notation.md §1: a sphere of
// radius R centred at (0, -d, 0), truncated by the trunk plane y = 0 (keep y >= 0),
// minus the frontal wedge incision between the half-planes φ = -αL and φ = +αR around
// the y axis. φ is measured from -z, positive towards -x (the frontal picture's right),
// the convention of framework/mechanics/constraints/Planes.h:
//     direction d(φ) = (-sin φ, 0, -cos φ),  plane of the half-plane: x = tan(φ) z.
// The kept material sweeps φ in [αR, 2π - αL].
//
// Optional rear incision (our choice, the paper gives no geometry): the base is cut free
// from the trunk (a slit in the plane y = 0, zero thickness) in the angular sectors next
// to the frontal wedge, φ in [αR, αR + βR] (rearRight) and [2π - αL - βL, 2π - αL]
// (rearLeft), from the rim inward to the radius ρ = rearInnerRadius. Those base parts are
// then sutured onto the trunk (f_y = 0, sliding) instead of being fixed.
#include <cmath>
#include <functional>
#include <numbers>

#include "framework/base/Types.h"

namespace sutura::breast {

struct BreastShape {
  double radius = 0.09;          // R, m
  double truncation = 0.02;      // d, m: sphere centre at (0, -d, 0)
  double alphaLeftDeg = 30;      // αL, degrees: left cut face at φ = -αL
  double alphaRightDeg = 30;     // αR, degrees: right cut face at φ = +αR
  int meridianSubdivisions = 6;  // n: element layers along each side of the meridian section
  // n on the left half (φ beyond the middle of the kept range, the left cut face's side);
  // 0 = n. n/2 or 2n give halves with different resolutions (non-matching cut faces).
  int meridianSubdivisionsLeft = 0;
  int angularLayers = 0;       // layers in φ over the kept range; 0 = automatic
  double rearLeftDeg = 0;      // βL, degrees (0: no rear cut on the left)
  double rearRightDeg = 0;     // βR, degrees
  double rearInnerRadius = 0;  // m: the rear slit runs from the rim inward to this radius
  double perturbation = 0;     // fraction of a meridian step; left and right faces then differ
  double rimGrading = 1;       // G >= 1: meridian elements at the rim G/c times smaller (BreastMeshGenerator)
  unsigned seed = 1;           // of the perturbation
  // Optional radial profile (a scanned breast, components/scan/ScannedBreast.h): the skin's
  // distance, m, from the centre (0, -d, 0) along the unit direction u (u.y > 0 above the
  // trunk plane). Empty: the sphere of `radius`. With a profile, `radius` and `truncation`
  // are nominal sizes (element spacing, layer counts) and every meridian section φ has its
  // own rim (where the ray meets y = 0), base radius and skin arc; it may throw to refuse
  // a direction (a scan that is not star-shaped about the centre).
  std::function<double(const Vec3& u)> skinRadius;

  static constexpr double degree = std::numbers::pi / 180.0;
  double apexHeight() const { return radius - truncation; }                                   // h = R - d
  double baseRadius() const { return std::sqrt(radius * radius - truncation * truncation); }  // a
  double keptAngle() const {
    return 2 * std::numbers::pi - (alphaLeftDeg + alphaRightDeg) * degree;
  }  // Θ, rad
  bool hasRearCut() const { return rearLeftDeg > 0 || rearRightDeg > 0; }
  int leftSubdivisions() const {
    return meridianSubdivisionsLeft > 0 ? meridianSubdivisionsLeft : meridianSubdivisions;
  }
  // The two halves meshed at different resolutions.
  bool twoResolutions() const { return leftSubdivisions() != meridianSubdivisions; }
  // Mirror symmetric under x -> -x (the plane φ = π halves the kept range): equal wedge and
  // rear angles, one resolution, no perturbation, no radial profile (a scan is never exactly
  // symmetric).
  bool mirrorSymmetric() const {
    return alphaLeftDeg == alphaRightDeg && rearLeftDeg == rearRightDeg && perturbation == 0 &&
           !twoResolutions() && !skinRadius;
  }
  // Volume of the truncated sphere (a spherical cap of height h): π h² (3R - h) / 3.
  double capVolume() const {
    const double h = apexHeight();
    return std::numbers::pi * h * h * (3 * radius - h) / 3.0;
  }
  // The cap minus the wedge: the exact volume the mesh approximates.
  double incisedVolume() const { return capVolume() * keptAngle() / (2 * std::numbers::pi); }
};

}  // namespace sutura::breast
