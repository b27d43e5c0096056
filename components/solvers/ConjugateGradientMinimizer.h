#pragma once
// Nonlinear conjugate gradients, the paper's minimiser (§3.4): Polak–Ribière directions
// (PR+, beta = max(0, ·)) restarted on steepest descent every `restartInterval` iterations
// or when a direction is not a descent direction, with a line search on the energy.
//
// Gradient: analytic (the problem's exact gradient; a strong-Wolfe line search on the
// energy and its slope), or the paper's forward differences
//   dE/dX_l ~ (E(X + eps e_l) - E(X)) / eps,
// one energy evaluation per unknown, with a line search on energy values only. Forward
// differences are the baseline the speed-up of the other solvers is measured against;
// their accuracy is limited to about eps |H| / 2 + 1e-16 |E| / eps (N), so the force
// tolerance must be looser than that.
#include "components/solvers/SolverSupport.h"
#include "framework/base/EnumWords.h"

namespace sutura {

enum class GradientMode { Analytic, ForwardDifference };
SUTURA_ENUM_WORDS(GradientMode, {GradientMode::Analytic, "analytic"},
                  {GradientMode::ForwardDifference, "forwardDifference"})
inline const char* toString(GradientMode m) { return enumWord(m); }

struct ConjugateGradientOptions {
  GradientMode gradient = GradientMode::Analytic;
  StoppingCriteria stop{1e-8, 1e-12, 20000};
  // Forward-difference step eps (m). Default 1e-8 m: error ~ 1e-8 m x stiffness / 2 plus
  // round-off 1e-16 |E| / 1e-8 m, about 1e-7 N for the breast model's stiffness and energy.
  double differenceStep = 1e-8;
  // Steepest-descent restart every this many iterations; 0: the number of unknowns.
  int restartInterval = 0;
  // Energy evaluations allowed per line search.
  int maxLineSearchEvaluations = 40;
};

class ConjugateGradientMinimizer : public Minimizer {
 public:
  explicit ConjugateGradientMinimizer(ConjugateGradientOptions options = {});
  SolveReport minimize(MinimizationProblem& problem, Vector& X, const IterationObserver& observe) override;
  const ConjugateGradientOptions& options() const { return options_; }

 private:
  ConjugateGradientOptions options_;
};

}  // namespace sutura
