#include "components/forcefields/SkinBendingForceField.h"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "components/forcefields/ForceFieldRegions.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(SkinBendingForceField, "SkinBending", "forcefield",
                          "Bending of the skin on a surface region: discrete-shell hinges with the plate "
                          "stiffness D = E h^3 / 12(1 - nu^2) (not in the paper)");

void SkinBendingForceField::init() {
  triangles_ = selectTriangles(*this, linkedMesh(), region);
  requireBoundaryTriangles(*this, linkedMesh(), region, allowInteriorFaces);
  try {
    hinges_ = surfaceHinges(triangles_);
  } catch (const std::invalid_argument& e) {
    fail(region, std::string("region '") + region() + "': " + e.what());
  }
  char line[200];
  std::snprintf(line, sizeof line, "%zu hinges on %zu triangles; bending stiffness D = %.3g N m",
                hinges_.size(), triangles_.size(), bendingStiffness());
  info(line);
}

std::unique_ptr<EnergyTerm> SkinBendingForceField::makeTerm(const TetMesh& rest) const {
  checkRest(rest);
  requirePositiveAreas(*this, rest, triangles_, region);
  return std::make_unique<SkinBendingTerm>(restHinges(hinges_, triangles_, rest.points, bendingStiffness()));
}

}  // namespace sutura
