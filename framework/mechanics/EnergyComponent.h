#pragma once
// Implemented by force-field components. The term is built when the stage solves, from
// the stage's rest configuration (for the gravity stage, the sutured shape).
#include <memory>

#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

class EnergyComponent {
 public:
  virtual ~EnergyComponent() = default;
  virtual std::unique_ptr<EnergyTerm> makeTerm(const TetMesh& rest) const = 0;
};

}  // namespace sutura
