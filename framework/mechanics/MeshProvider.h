#pragma once
// Implemented by components that own a mesh (loaders, generators): others link to them.
#include "framework/mechanics/TetMesh.h"

namespace sutura {

class MeshProvider {
 public:
  virtual ~MeshProvider() = default;
  // Valid after the provider's init().
  virtual const TetMesh& mesh() const = 0;
};

}  // namespace sutura
