#pragma once
// The fields of the incision and of its meshing, shared by the breast geometries
// (BreastGeometry, ScannedBreast): the frontal wedge, the rear cut, the resolution (with
// optional non-matching halves) and the perturbation. A member of its owner: the fields
// register on the owner where the member is declared, under these names.
#include "components/breast/BreastShape.h"
#include "framework/core/Component.h"

namespace sutura::breast {

struct IncisionFields {
  explicit IncisionFields(Component* owner);
  Data<double> alphaL;
  Data<double> alphaR;
  Data<int> resolution;
  Data<int> resolutionLeft;
  Data<int> angularLayers;
  Data<double> rearAngleLeft;
  Data<double> rearAngleRight;
  Data<double> rearInnerRadius;
  Data<double> perturbation;
  Data<int> seed;
  Data<double> rimGrading;

  // Sets the shape's incision and meshing from the fields (its size is the owner's).
  void applyTo(BreastShape& shape) const;
  // The overrides of the owner at `path` (as --set names it: "breast") that halve its element
  // layers, rounded up: resolution, and resolutionLeft and angularLayers where they are set;
  // "" below resolution 8 (a level of 4 layers is the coarsest that still closes well).
  std::string coarserOverrides(const std::string& path) const;
};

}  // namespace sutura::breast
