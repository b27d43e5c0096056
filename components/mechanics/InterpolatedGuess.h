#pragma once
// <InterpolatedGuess>: a stage's first guess from another stage's solution on another mesh
// of the same body, usually a coarser one (grid sequencing, or nested iteration): the
// displacement of that solution from its own rest shape, interpolated linearly at this
// stage's rest nodes. Newton started from a coarse solution needs a number of iterations
// that no longer grows with the refinement, where from a geometric guess it does.
//
//   <MechanicalState name="state" mesh="@/coarse"/> ... in a node solved first
//   <InterpolatedGuess name="fromCoarse" source="@/coarseSuture/state"/>
//   <MechanicalState name="state" mesh="@/breast" initialGuess="@fromCoarse"/>
//
// The stage projects the guess onto its own constraints, as it does every guess.
#include "framework/core/Component.h"
#include "framework/mechanics/InitialGuessSource.h"
#include "framework/mechanics/mesh/DisplacementTransfer.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {

class InterpolatedGuess : public Component, public InitialGuessSource {
 public:
  RequiredLink<MechanicalState> source{
      this, "source",
      "Solved state of an earlier stage on another mesh of the same body (e.g. @/coarseSuture/state); its "
      "displacement from its rest shape is interpolated at this stage's rest nodes"};
  Data<double> maxOutside{
      this,
      "maxOutside",
      mesh::kDefaultMaxOutside,
      "A rest node of this stage may lie outside the other stage's rest mesh (a finer mesh's boundary node "
      "just outside a coarser polyhedron) by at most this multiple of the nearest tetrahedron's height, measured "
      "as its most negative barycentric coordinate; the displacement is extrapolated linearly there. A node "
      "further out is an error: the two meshes are not of the same body",
      "",
      InRange(0, 10)};

  void init() override;
  Vector initialPositions(const TetMesh& rest) const override;
};

}  // namespace sutura
