#include "components/breast/WedgeClosingGuess.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "components/breast/WedgeClosingMap.h"
#include "framework/mechanics/constraints/Planes.h"
#include "framework/mechanics/mesh/RegionChecks.h"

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

struct WedgeClosingGuess::Plan {
  breast::ClosingNodes nodes;
  breast::WedgeClosing closing;
};

WedgeClosingGuess::Plan WedgeClosingGuess::plan(const TetMesh& rest) const {
  auto nodesOf = [&](const Data<std::string>& field, bool required) -> std::vector<int> {
    if (!rest.hasRegion(field())) {
      if (required || field.isSet())
        fail(field, "the mesh has no region '" + field() + "'" +
                        (rest.source.empty() ? std::string() : " (" + rest.source + ")"));
      return {};
    }
    return rest.region(field()).nodes;
  };
  Plan p;
  p.nodes.cutLeft = nodesOf(cutLeft, true);
  p.nodes.cutRight = nodesOf(cutRight, true);
  p.nodes.slidingLeft = nodesOf(slidingLeft, false);
  p.nodes.slidingRight = nodesOf(slidingRight, false);
  p.closing.alphaLeftDeg = alphaL();
  p.closing.alphaRightDeg = alphaR();
  p.closing.thetaDeg = thetaDegrees();
  try {
    p.closing.blendHeight =
        blendHeight() > 0 ? blendHeight() : breast::automaticBlendHeight(rest, p.closing, p.nodes);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  return p;
}

Vector WedgeClosingGuess::initialPositions(const TetMesh& rest) const {
  const Plan p = plan(rest);
  // The closing turns each cut face from its plane phi = -alphaL / +alphaR: a face off its
  // plane (a wrong angle, a wrong region) gives a wrong guess.
  const double size = (rest.points.rowwise().maxCoeff() - rest.points.rowwise().minCoeff()).norm();
  for (const auto& [field, angle] : {std::pair{&cutLeft, -alphaL()}, std::pair{&cutRight, alphaR()}}) {
    const auto plane =
        constraints::halfPlaneAtAngle(Vec3::Zero(), Vec3::UnitY(), -Vec3::UnitZ(), angle).plane;
    const double d = mesh::largestPlaneDistance(rest, rest.region((*field)()), plane.normal, plane.offset);
    if (d > 1e-6 * size) {
      char line[240];
      std::snprintf(line, sizeof line,
                    "region '%s' is up to %.3g m off the plane phi = %.2f deg it is turned from: check %s",
                    (*field)().c_str(), d, angle, angle < 0 ? "alphaL" : "alphaR");
      warn(line);
    }
  }
  try {
    Vector x = breast::closeWedge(rest, p.closing, p.nodes);
    const double j = breast::minJacobian(rest, x);
    char line[200];
    std::snprintf(line, sizeof line,
                  "closing guess onto theta = %.2f deg, blend height %.4f m: min det F %.3f",
                  p.closing.thetaDeg, p.closing.blendHeight, j);
    info(line);
    if (!(j > 0))
      warn(closingSteps() == 1
               ? "the closing guess inverts elements; closingSteps=\"0\" closes by continuation"
               : "the closing guess inverts elements: the stage closes by continuation");
    return x;
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

Vector WedgeClosingGuess::continuationGuess(const TetMesh& rest, const Vector& previous, double previousT,
                                            double t) const {
  const Plan p = plan(rest);
  try {
    return breast::turnAroundAxis(previous, breast::closingTurns(rest, p.closing, p.nodes), t - previousT);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

SUTURA_REGISTER_COMPONENT(
    WedgeClosingGuess, "WedgeClosingGuess", "mechanics",
    "First guess of the suture: turns the kept breast around the y axis to close the frontal wedge");

}  // namespace sutura
