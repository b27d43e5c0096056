#pragma once
// A stage solved by continuation in a parameter t: at t = 0 the rest shape satisfies the
// stage's conditions, at t = 1 they are the stage's own; the stage is solved at t_1 < t_2 <
// ... < 1, each from the solution of the last (StageSolve.cpp). A closing that is too large
// for one step from the rest shape (a first guess that would invert elements on a mesh it
// was not tuned for) is then a sequence of small ones.
#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

// Implemented by the stage's initial-guess component to drive the continuation.
class ContinuationSource {
 public:
  virtual ~ContinuationSource() = default;
  // Steps to take: 1 solves the stage once from initialPositions(); 0 lets the stage choose
  // (one step when that guess is good, else steps halved until each guess is).
  virtual int continuationSteps() const = 0;
  // Positions at parameter t, from the solution `previous` (3N) at `previousT` < t
  // (previousT = 0: `previous` is the rest shape).
  virtual Vector continuationGuess(const TetMesh& rest, const Vector& previous, double previousT,
                                   double t) const = 0;
};

// Implemented by constraint components whose conditions change along the continuation;
// the others declare their conditions unchanged at every t.
class ContinuableConstraint {
 public:
  virtual ~ContinuableConstraint() = default;
  // The conditions at parameter t in [0, 1]; t = 1 must equal addConditions().
  virtual void addConditionsAt(ConstraintSet& set, const TetMesh& rest, double t) const = 0;
};

}  // namespace sutura
