#pragma once
// Pseudo-time dynamic relaxation: the equilibrium grad E(X) = 0 as the rest state of damped
// fictitious dynamics M v' = -grad E(X), X' = v, integrated by central differences with a
// unit pseudo-time step. The diagonal mass comes from a Gershgorin bound of the Hessian,
// M_ii = massSafety / 4 * sum_j |H_ij|, so that the highest frequency obeys h w_max <= 2
// (the central-difference stability limit); see Underwood, "Dynamic relaxation", in
// Computational Methods for Transient Analysis (1983), ch. 5, and Barnes, Int J Space
// Struct 14 (1999) for kinetic damping.
#include "components/solvers/SolverSupport.h"
#include "framework/base/EnumWords.h"

namespace sutura {

enum class RelaxationDamping {
  // Undamped motion; when the kinetic energy passes a peak, go back to the previous
  // iterate (the energy minimum along the path) and restart from rest (Cundall, Barnes).
  Kinetic,
  // Viscous damping c M v, with c = 2 w_min re-estimated every step from a Rayleigh
  // quotient of the local diagonal stiffness (Underwood 1983): critical damping of the
  // lowest mode.
  Adaptive,
};
SUTURA_ENUM_WORDS(RelaxationDamping, {RelaxationDamping::Kinetic, "kinetic"},
                  {RelaxationDamping::Adaptive, "adaptive"})
inline const char* toString(RelaxationDamping d) { return enumWord(d); }

struct DynamicRelaxationOptions {
  RelaxationDamping damping = RelaxationDamping::Kinetic;
  StoppingCriteria stop{1e-8, 1e-12, 100000};
  // Scale of the Gershgorin mass (>= 1; 1 is the bare stability bound, h w_max <= 2/sqrt(s)).
  // 3 (h w_max <= 1.15): with less, the stiffest modes turn their velocity almost every
  // step and kinetic damping restarts at nearly every step (tests: 60000 iterations at
  // 1.2 against 160 at 3 on one block); adaptive damping is fastest near 1.2 but
  // at most ~1.5x slower at 3.
  double massSafety = 3.0;
  // Recompute the mass from the current Hessian after this many iterations (at the next
  // kinetic restart for kinetic damping); 0: only at the start. The Hessian of a
  // hyperelastic body stiffens as it deforms, and the bound must follow it.
  int massUpdateInterval = 200;
};

class DynamicRelaxationMinimizer : public Minimizer {
 public:
  explicit DynamicRelaxationMinimizer(DynamicRelaxationOptions options = {});
  SolveReport minimize(MinimizationProblem& problem, Vector& X, const IterationObserver& observe) override;
  const DynamicRelaxationOptions& options() const { return options_; }

 private:
  DynamicRelaxationOptions options_;
};

}  // namespace sutura
