#include "components/loaders/BoxGenerator.h"

#include <algorithm>

#include "framework/base/MemoryBudget.h"
#include "framework/mechanics/mesh/BoxMesh.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    BoxGenerator, "BoxGenerator", "loader",
    "Structured tetrahedral box or beam with named faces, edges and corners (validation scenes)");

void BoxGenerator::init() {
  const std::vector<int>& d = divisions();
  // In double: the product of three ints overflows long long (and would wrap past the cap).
  const double cells = double(d[0]) * double(d[1]) * double(d[2]);
  if (cells > 50'000'000.0)
    fail(divisions, "too many cells (" + std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " +
                        std::to_string(d[2]) + "); at most 50 million");
  const double nodes = double(d[0] + 1LL) * double(d[1] + 1LL) * double(d[2] + 1LL);
  checkMemoryEstimate(tetMeshRunBytes(nodes, 6 * cells), "this box", location(), label(), "divisions");
  TetMesh mesh = guardedRead("size", [&] { return mesh::makeBoxMesh(origin(), size(), {d[0], d[1], d[2]}); });
  setMesh(std::move(mesh), "size");
}

std::string BoxGenerator::coarserMeshOverrides() const {
  const std::vector<int>& d = divisions();
  if (*std::max_element(d.begin(), d.end()) < 4) return "";
  std::string text = settingPath() + ".divisions=";
  for (std::size_t i = 0; i < d.size(); ++i) text += (i ? " " : "") + std::to_string((d[i] + 1) / 2);
  return text;
}

}  // namespace sutura
