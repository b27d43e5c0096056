#pragma once
// Implemented by components that propose a starting configuration for a stage (a closing
// map, another stage's solution). The stage projects the guess onto its constraints
// (least squares through x = P X + c), so a guess need only be close and not invert.
#include "framework/mechanics/TetMesh.h"

namespace sutura {

class InitialGuessSource {
 public:
  virtual ~InitialGuessSource() = default;
  // Positions (3N, node-major) for the stage whose rest configuration is `rest`.
  virtual Vector initialPositions(const TetMesh& rest) const = 0;
};

}  // namespace sutura
