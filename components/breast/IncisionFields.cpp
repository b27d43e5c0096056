#include "components/breast/IncisionFields.h"

#include <algorithm>

namespace sutura::breast {

IncisionFields::IncisionFields(Component* owner)
    : alphaL{owner,
             "alphaL",
             30.0,
             "Left angle of the frontal wedge: the left cut face is the half-plane at phi = -alphaL (phi measured around "
             "the y axis from -z, positive towards -x, the right of the frontal picture)",
             "deg",
             InRange(0, 120)},
      alphaR{owner, "alphaR",
             30.0,  "Right angle of the frontal wedge: the right cut face is at phi = +alphaR",
             "deg", InRange(0, 120)},
      resolution{
          owner,
          "resolution",
          6,
          "Element layers along each side of the meridian section (axis, base, skin arc); ~n^2 * layers tetrahedra",
          "",
          InRange(2, 200)},
      resolutionLeft{
          owner,
          "resolutionLeft",
          0,
          "Meridian layers of the left half (phi beyond the middle of the kept range, the left cut face's side): "
          "resolution / 2 or 2 resolution mesh the two halves differently, so the cut faces and suture lines have "
          "different node counts (each half gets its own automatic angularLayers; they meet in one transition layer "
          "at the middle of the range). 0 = resolution",
          "",
          InRange(0, 200)},
      angularLayers{
          owner,
          "angularLayers",
          0,
          "Element layers in phi over the kept range; 0 = automatic (circumferential spacing at the rim "
          "equal to the meridian spacing). Near the axis 2, 4, 8... layers are merged into one where the count allows "
          "(divisible by them, and by twice them for a mirror-symmetric shape), so the tetrahedra at the axis keep a "
          "wide angle",
          "",
          InRange(0, 2000)},
      rearAngleLeft{
          owner,
          "rearAngleLeft",
          0.0,
          "Rear incision, left: the base is cut free from the trunk over phi in [-alphaL - rearAngleLeft, -alphaL] "
          "(region rearLeft, sutured onto the trunk plane instead of fixed); 0 = no rear cut on this side",
          "deg",
          NonNegative()},
      rearAngleRight{
          owner,
          "rearAngleRight",
          0.0,
          "Rear incision, right: base cut free over phi in [alphaR, alphaR + rearAngleRight] (region rearRight)",
          "deg",
          NonNegative()},
      rearInnerRadius{
          owner,
          "rearInnerRadius",
          0.0,
          "The rear slit runs from the rim inward to this distance from the axis (0: up to the axis; rounded up to a "
          "meridian node)",
          "m",
          NonNegative()},
      perturbation{
          owner,
          "perturbation",
          0.0,
          "Moves the meridian nodes by up to this fraction of a meridian step, growing from 0 at the right cut face to "
          "full at the left one, so that the two cut faces (and suture lines) have non-matching meshes",
          "",
          InRange(0, 0.25)},
      seed{owner, "seed", 1, "Seed of the perturbation", "", NonNegative()},
      rimGrading{
          owner,
          "rimGrading",
          1.0,
          "Grading of the meridian section towards the rim circle (the fold, where the skin, the base and the "
          "edges of the released sectors meet, the worst singular line of the suture stage): with G = "
          "rimGrading the meridian elements there are G/c times smaller than the uniform lattice's "
          "(c = 1/(1 - (1 - 1/G)/4): 2.5 times for G = 3), growing linearly over half the section to c "
          "times larger; 1 = uniform (the default), 3 for convergence studies. The angular layers stay as "
          "they are",
          "",
          InRange(1, 8)} {}

void IncisionFields::applyTo(BreastShape& shape) const {
  shape.alphaLeftDeg = alphaL();
  shape.alphaRightDeg = alphaR();
  shape.meridianSubdivisions = resolution();
  shape.meridianSubdivisionsLeft = resolutionLeft();
  shape.angularLayers = angularLayers();
  shape.rearLeftDeg = rearAngleLeft();
  shape.rearRightDeg = rearAngleRight();
  shape.rearInnerRadius = rearInnerRadius();
  shape.perturbation = perturbation();
  shape.seed = static_cast<unsigned>(seed());
  shape.rimGrading = rimGrading();
}

std::string IncisionFields::coarserOverrides(const std::string& path) const {
  if (resolution() < 8) return "";
  auto half = [](int n) { return (n + 1) / 2; };
  // Two resolutions stay in the ratio 2 (resolutionLeft twice resolution, or half of it).
  const int n = resolution(), left = resolutionLeft();
  int coarse = half(n), coarseLeft = left == 0 ? 0 : half(left);
  if (left == 2 * n) coarseLeft = 2 * coarse;
  if (2 * left == n) coarse = 2 * coarseLeft;
  std::string text = path + ".resolution=" + std::to_string(coarse);
  if (left > 0) text += ";" + path + ".resolutionLeft=" + std::to_string(coarseLeft);
  if (angularLayers() > 0)  // at least 3, the field's lower limit
    text += ";" + path + ".angularLayers=" + std::to_string(std::max(3, half(angularLayers())));
  return text;
}

}  // namespace sutura::breast
