#include "components/loaders/BoxGenerator.h"

#include "framework/mechanics/mesh/BoxMesh.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    BoxGenerator, "BoxGenerator", "loader",
    "Structured tetrahedral box or beam with named faces, edges and corners (validation scenes)");

void BoxGenerator::init() {
  const std::vector<int>& d = divisions();
  const long long cells = static_cast<long long>(d[0]) * d[1] * d[2];
  if (cells > 50'000'000LL)
    fail(divisions, "too many cells (" + std::to_string(cells) + "); at most 50 million");
  TetMesh mesh = guardedRead("size", [&] { return mesh::makeBoxMesh(origin(), size(), {d[0], d[1], d[2]}); });
  setMesh(std::move(mesh), "size");
}

}  // namespace sutura
