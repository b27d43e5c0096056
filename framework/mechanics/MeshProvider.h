#pragma once
// Implemented by components that own a mesh (loaders, generators): others link to them.
#include <string>

#include "framework/mechanics/TetMesh.h"

namespace sutura {

class MeshProvider {
 public:
  virtual ~MeshProvider() = default;
  // Valid after the provider's init().
  virtual const TetMesh& mesh() const = 0;
  // Grid sequencing (`sutura run --coarse auto`): the overrides, "PATH.FIELD=VALUE" joined by
  // ';', that make this provider build the same body with about half the element layers;
  // "" when it cannot (a mesh read from a file, or one already too coarse to halve).
  virtual std::string coarserMeshOverrides() const { return ""; }
};

}  // namespace sutura
