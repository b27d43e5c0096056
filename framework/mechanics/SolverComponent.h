#pragma once
// Implemented by solver components: swapping solvers is replacing one XML element.
#include <memory>

#include "framework/mechanics/Minimizer.h"

namespace sutura {

class SolverComponent {
 public:
  virtual ~SolverComponent() = default;
  virtual std::unique_ptr<Minimizer> makeMinimizer() const = 0;
};

}  // namespace sutura
