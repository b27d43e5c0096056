#include "components/mechanics/InterpolatedGuess.h"

#include <cstdio>

#include "framework/mechanics/mesh/DisplacementTransfer.h"
#include "framework/stage/StageOrder.h"

namespace sutura {

void InterpolatedGuess::init() {
  requireEarlierState(*this, source, "when this guess is needed: it must come first");
}

Vector InterpolatedGuess::initialPositions(const TetMesh& rest) const {
  const MechanicalState& from = *source.get();
  if (!from.solved())
    fail(source, "state " + from.path() + " has not been solved: it must come earlier in the scene");
  if (from.mesh().tetCount() == 0)
    fail(source, "state " + from.path() + " has no tetrahedra to interpolate from");
  if (!from.converged()) warn("initial guess interpolated from " + from.path() + ", which did not converge");
  mesh::TransferReport report;
  Vector guess = mesh::transferDisplacement(from.mesh(), from.positions(), rest, report);
  if (std::string why = mesh::transferProblem(report, rest, from.path(), maxOutside()); !why.empty())
    fail(maxOutside, why + " (maxOutside)");
  if (std::string w = mesh::transferVolumeWarning(report, from.path()); !w.empty()) warn(w);
  info(mesh::transferNote(report, rest, from.path()));
  return guess;
}

SUTURA_REGISTER_COMPONENT(
    InterpolatedGuess, "InterpolatedGuess", "mechanics",
    "First guess from another stage's solution on another (e.g. coarser) mesh of the same body, "
    "interpolated at this stage's rest nodes (grid sequencing)");

}  // namespace sutura
