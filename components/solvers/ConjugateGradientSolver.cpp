// <ConjugateGradientSolver>: the paper's nonlinear conjugate gradients (ConjugateGradientMinimizer).
#include <memory>

#include "components/solvers/ConjugateGradientMinimizer.h"
#include "components/solvers/StoppingFields.h"
#include "framework/core/Component.h"
#include "framework/mechanics/SolverComponent.h"

namespace sutura {

class ConjugateGradientSolver : public Component, public SolverComponent {
 public:
  Data<GradientMode> gradient{
      this, "gradient", GradientMode::Analytic,
      "analytic: the exact gradient; forwardDifference: the paper's (E(X + eps e_l) - E(X)) / eps, "
      "one energy per unknown (the speed baseline; accuracy about eps |H| / 2 + 1e-16 |E| / eps, "
      "so use a looser forceTolerance)"};
  StoppingFields stop{this, 20000};
  Data<double> differenceStep{this, "differenceStep", 1e-8, "Forward-difference step eps", "m", Positive()};
  Data<int> restartInterval{
      this, "restartInterval", 0,
      "Restart on steepest descent every this many iterations (0: the number of unknowns)", NonNegative()};

  std::unique_ptr<Minimizer> makeMinimizer() const override {
    ConjugateGradientOptions o;
    o.gradient = gradient();
    o.stop = stop.criteria();
    o.differenceStep = differenceStep();
    o.restartInterval = restartInterval();
    return std::make_unique<ConjugateGradientMinimizer>(o);
  }
};

SUTURA_REGISTER_COMPONENT(
    ConjugateGradientSolver, "ConjugateGradientSolver", "solver",
    "The paper's nonlinear conjugate gradients (Polak-Ribiere, energy line search; analytic or forward-difference gradient)");

}  // namespace sutura
