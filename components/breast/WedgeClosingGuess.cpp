#include "components/breast/WedgeClosingGuess.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "components/breast/WedgeClosingMap.h"

namespace sutura {

void WedgeClosingGuess::init() {
  if (alphaL() + alphaR() >= 300) fail(alphaR, "alphaL + alphaR must be below 300 degrees");
  const double th = thetaDegrees();
  if (!(th >= -alphaL() && th <= alphaR()))
    fail(theta, "the suture plane must lie inside the wedge, in [-alphaL, alphaR] = [" +
                    std::to_string(-alphaL()) + ", " + std::to_string(alphaR()) + "] degrees");
}

double WedgeClosingGuess::thetaDegrees() const {
  return theta.isSet() ? theta() : 0.5 * (alphaR() - alphaL());
}

Vector WedgeClosingGuess::initialPositions(const TetMesh& rest) const {
  auto nodesOf = [&](const Data<std::string>& field, bool required) -> std::vector<int> {
    if (!rest.hasRegion(field())) {
      if (required || field.isSet())
        fail(field, "the mesh has no region '" + field() + "'" +
                        (rest.source.empty() ? std::string() : " (" + rest.source + ")"));
      return {};
    }
    return rest.region(field()).nodes;
  };
  breast::ClosingNodes nodes;
  nodes.cutLeft = nodesOf(cutLeft, true);
  nodes.cutRight = nodesOf(cutRight, true);
  nodes.slidingLeft = nodesOf(slidingLeft, false);
  nodes.slidingRight = nodesOf(slidingRight, false);

  breast::WedgeClosing closing;
  closing.alphaLeftDeg = alphaL();
  closing.alphaRightDeg = alphaR();
  closing.thetaDeg = thetaDegrees();
  try {
    closing.blendHeight =
        blendHeight() > 0 ? blendHeight() : breast::automaticBlendHeight(rest, closing, nodes);
    Vector x = breast::closeWedge(rest, closing, nodes);
    const double j = breast::minJacobian(rest, x);
    char line[200];
    std::snprintf(line, sizeof line,
                  "closing guess onto theta = %.2f deg, blend height %.4f m: min det F %.3f",
                  closing.thetaDeg, closing.blendHeight, j);
    info(line);
    if (!(j > 0)) warn("the closing guess inverts elements; try a larger blendHeight");
    return x;
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

SUTURA_REGISTER_COMPONENT(
    WedgeClosingGuess, "WedgeClosingGuess", "mechanics",
    "First guess of the suture: turns the kept breast around the y axis to close the frontal wedge");

}  // namespace sutura
