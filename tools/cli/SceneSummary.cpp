#include "tools/cli/SceneSummary.h"

#include <cstdio>
#include <ostream>
#include <set>

#include "framework/core/Scene.h"
#include "framework/mechanics/MeshProvider.h"
#include "framework/mechanics/mesh/RegionChecks.h"

namespace sutura::cli {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

void printMesh(const TetMesh& mesh, const std::string& indent, std::ostream& out) {
  out << indent << "mesh: " << mesh.nodeCount() << " nodes, " << mesh.tetCount() << " tetrahedra";
  if (mesh.tetCount() > 0) out << ", volume " << number(mesh.totalVolume() * 1e6) << " mL";
  out << '\n';
  if (!mesh.regions.empty()) {
    out << indent << "regions:\n";
    for (const std::string& line : mesh::describeRegions(mesh)) out << indent << "  " << line << '\n';
  }
  if (mesh.tetCount() == 0) return;
  MeshQuality q = mesh.quality();
  out << indent << "quality: dihedral angles " << number(q.minDihedralDegrees) << "-"
      << number(q.maxDihedralDegrees) << " deg, smallest volume " << number(q.minVolume)
      << " m^3, largest aspect ratio " << number(q.maxAspectRatio) << " (1 = regular)\n";
}

void printNode(const Node& node, int depth, std::set<const TetMesh*>& meshesShown, std::ostream& out) {
  std::string indent(2 * depth, ' ');
  for (const Node::Entry& e : node.entries()) {
    if (const auto* c = std::get_if<Component*>(&e)) {
      const Component& comp = **c;
      out << indent << comp.className() << " '" << comp.name() << "' (" << componentStateName(comp.state())
          << ")\n";
      for (const std::string& line : comp.summary()) out << indent << "    " << line << '\n';
      // A component's mesh is shown once, by the first component that provides it.
      if (const auto* provider = dynamic_cast<const MeshProvider*>(&comp)) {
        const TetMesh& mesh = provider->mesh();
        if (meshesShown.insert(&mesh).second) printMesh(mesh, indent + "    ", out);
      }
    } else {
      const Node& child = *std::get<Node*>(e);
      out << indent << "Node '" << child.name() << "'\n";
      printNode(child, depth + 1, meshesShown, out);
    }
  }
}

}  // namespace

void printSceneSummary(const Scene& scene, std::ostream& out) {
  std::size_t components = scene.components().size(), nodes = scene.nodes().size();
  out << scene.file() << ": " << components << (components == 1 ? " component" : " components") << " in "
      << nodes << (nodes == 1 ? " node" : " nodes") << "; parsed, linked and initialised (nothing solved)\n";
  std::set<const TetMesh*> meshesShown;
  printNode(scene.root(), 1, meshesShown, out);
  int warnings = 0;
  for (const Message& m : scene.messageList()) warnings += m.severity == Severity::Warning;
  if (warnings > 0) out << warnings << (warnings == 1 ? " warning" : " warnings") << " (see above)\n";
}

}  // namespace sutura::cli
