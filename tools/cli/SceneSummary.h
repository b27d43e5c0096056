#pragma once
// What `sutura check` prints about a scene after link and init: its tree, each component's
// own summary() lines, and, for every component that provides a mesh, the mesh's size,
// regions and element quality.
#include <iosfwd>

namespace sutura {
class Scene;
}

namespace sutura::cli {

void printSceneSummary(const Scene& scene, std::ostream& out);

}  // namespace sutura::cli
