#pragma once
// The stopping criteria every solver component declares, with the same names, units and
// meaning (SolverSupport.h StoppingCriteria).
#include "components/solvers/SolverSupport.h"
#include "framework/core/Component.h"

namespace sutura {

struct StoppingFields {
  StoppingFields(Component* owner, int defaultMaxIterations)
      : forceTolerance(
            owner, "forceTolerance", 1e-8,
            "Converged when the largest reduced force |dE/dX|_inf is at most this. Nodal forces of the "
            "breast model are 1e-5..1e-2 N, so the default is 1e-3..1e-6 of them",
            "N", Positive()),
        stepTolerance(
            owner, "stepTolerance", 1e-12,
            "Stop (stalled; converged only if the force test holds too) when the largest change of an "
            "unknown in one iteration is at most this",
            "m", NonNegative()),
        maxIterations(owner, "maxIterations", defaultMaxIterations,
                      "Stop, not converged, after this many iterations", AtLeast(1)) {}
  StoppingCriteria criteria() const {
    StoppingCriteria c;
    c.residualTolerance = forceTolerance();
    c.stepTolerance = stepTolerance();
    c.maxIterations = maxIterations();
    return c;
  }
  Data<double> forceTolerance;
  Data<double> stepTolerance;
  Data<int> maxIterations;
};

}  // namespace sutura
