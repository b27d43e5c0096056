#include "components/mechanics/InterpolatedGuess.h"

#include <cstdio>

#include "framework/core/Node.h"
#include "framework/core/Scene.h"
#include "framework/mechanics/mesh/DisplacementTransfer.h"

namespace sutura {

void InterpolatedGuess::init() {
  const Scene* scene = node() ? node()->scene() : nullptr;
  if (scene && !scene->runsBefore(*source.get(), *this))
    fail(source,
         "state " + source->path() +
             " comes later in the scene, so it is not solved when this guess is needed: it must come first");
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
