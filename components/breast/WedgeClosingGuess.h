#pragma once
// <WedgeClosingGuess>: the suture stage's first guess, a smooth closing map of the frontal
// wedge around the y axis (WedgeClosingMap.h). Link it from the stage's state:
//
//   <WedgeClosingGuess name="closing" alphaL="@/breast.alphaL" alphaR="@/breast.alphaR" theta="0"/>
//   <MechanicalState name="state" mesh="@/breast" initialGuess="@closing"/>
//
// Works for any mesh whose cut faces are named regions (generated or read from Gmsh).
#include "framework/core/Component.h"
#include "framework/mechanics/Continuation.h"
#include "framework/mechanics/InitialGuessSource.h"

namespace sutura {

class WedgeClosingGuess : public Component, public InitialGuessSource, public ContinuationSource {
 public:
  Data<double> alphaL{this,  "alphaL",
                      30.0,  "Left wedge angle: the left cut face lies at phi = -alphaL",
                      "deg", InRange(0, 179)};
  Data<double> alphaR{this,  "alphaR",
                      30.0,  "Right wedge angle: the right cut face lies at phi = +alphaR",
                      "deg", InRange(0, 179)};
  Data<double> theta{
      this, "theta", 0.0,
      "Angle of the suture plane the faces are turned onto, in [-alphaL, alphaR]; default (when not given) the "
      "signed mean (alphaR - alphaL) / 2",
      "deg"};
  Data<std::string> cutLeft{this, "cutLeft", "cutLeft", "Surface region of the left cut face"};
  Data<std::string> cutRight{this, "cutRight", "cutRight", "Surface region of the right cut face"};
  Data<std::string> slidingLeft{
      this, "slidingLeft", "rearLeft",
      "Rear face next to the left cut face (turned with the closing, fading out across its sector); a missing "
      "region is skipped unless this field is given"};
  Data<std::string> slidingRight{this, "slidingRight", "rearRight", "Rear face next to the right cut face"};
  Data<double> blendHeight{
      this,
      "blendHeight",
      0.0,
      "Height above the trunk plane over which the closing fades in (the back stays in place); 0 = automatic: "
      "the first of 1, 1.5, 2, 3, 4 times the mesh height whose guess has min det F >= 0.3 (taller blends keep "
      "the fold corners unfolded when a face turns far, shorter ones give Newton a smoother start)",
      "m",
      NonNegative()};
  Data<int> closingSteps{
      this,
      "closingSteps",
      0,
      "Close by continuation in this many steps (the cut-face planes turned from their open angles to theta, "
      "each step solved from the last, knitting in the last step; 1: one step from this guess); 0 = automatic: "
      "one step when this guess is good (min det F >= 0.2 on the constraints), else steps halved until each "
      "step's guess is and its solve converges",
      "",
      NonNegative()};

  void init() override;
  double thetaDegrees() const;
  Vector initialPositions(const TetMesh& rest) const override;
  int continuationSteps() const override { return closingSteps(); }
  Vector continuationGuess(const TetMesh& rest, const Vector& previous, double previousT,
                           double t) const override;

 private:
  struct Plan;
  Plan plan(const TetMesh& rest) const;
};

}  // namespace sutura
