// <DynamicRelaxationSolver>: pseudo-time damped dynamics to equilibrium (DynamicRelaxationMinimizer).
#include <memory>

#include "components/solvers/DynamicRelaxationMinimizer.h"
#include "components/solvers/StoppingFields.h"
#include "framework/core/Component.h"
#include "framework/mechanics/SolverComponent.h"

namespace sutura {

class DynamicRelaxationSolver : public Component, public SolverComponent {
 public:
  Data<RelaxationDamping> damping{
      this, "damping", RelaxationDamping::Kinetic,
      "kinetic: undamped motion restarted from rest at each kinetic-energy peak (Cundall; Barnes "
      "1999); adaptive: viscous damping re-estimated each step to damp the lowest mode critically "
      "(Underwood 1983)"};
  StoppingFields stop{this, 100000};
  Data<double> massSafety{
      this, "massSafety", 3.0,
      "Scale of the fictitious diagonal mass over its stability bound (Gershgorin row sums of the "
      "Hessian / 4, unit pseudo-time step); larger is safer and slower. Below ~3 kinetic damping "
      "restarts at almost every step on stiff modes; adaptive damping tolerates 1.2",
      AtLeast(1.0)};
  Data<int> massUpdateInterval{
      this, "massUpdateInterval", 200,
      "Recompute the mass from the current Hessian after this many iterations (0: only at "
      "the start)",
      NonNegative()};

  std::unique_ptr<Minimizer> makeMinimizer() const override {
    DynamicRelaxationOptions o;
    o.damping = damping();
    o.stop = stop.criteria();
    o.massSafety = massSafety();
    o.massUpdateInterval = massUpdateInterval();
    return std::make_unique<DynamicRelaxationMinimizer>(o);
  }
};

SUTURA_REGISTER_COMPONENT(
    DynamicRelaxationSolver, "DynamicRelaxationSolver", "solver",
    "Pseudo-time dynamic relaxation: Gershgorin mass, kinetic or adaptive (Underwood) damping");

}  // namespace sutura
