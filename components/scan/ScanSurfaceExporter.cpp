#include "components/scan/ScanSurfaceExporter.h"

#include "components/exporters/ExporterSupport.h"
#include "components/scan/SurfaceWriter.h"
#include "framework/stage/StageNaming.h"

namespace sutura {
namespace {

void writeSkin(const Component& exporter, const scan::ScanFrame& frame, const Vector& x,
               const std::vector<std::array<int, 3>>& triangles, const std::string& name,
               const std::string& stage, const std::string& kind, RunContext& context) {
  std::vector<Vec3> points(x.size() / 3);
  for (size_t v = 0; v < points.size(); ++v) points[v] = frame.toScan(nodeOf(x, static_cast<int>(v)));
  const std::string path = context.outputFile(name).string();
  try {
    scan::writeBinaryStl(path, points, triangles, "sutura " + stage + " skin, scan frame and unit");
  } catch (const std::runtime_error& e) {
    exporter.fail(e.what());
  }
  context.recordOutput({stage, kind, name});
}

}  // namespace

void ScanSurfaceExporter::run(RunContext& context) {
  const MechanicalState& s = solvedState(*this, stateLink);
  const ScannedBreast& breast = *scanLink.get();
  const SkinSurface skin = skinSurface(*this, s.mesh(), skinRegion);
  if (!restFile().empty() && !s.restFrom && s.topology.get()) {
    const auto* meshComponent = dynamic_cast<const Component*>(s.topology.get());
    const std::string name = expandStagePattern(restFile(), meshComponent ? meshComponent->name() : "mesh");
    if (!context.hasOutput(name)) {
      const TetMesh& mesh = s.topology->mesh();
      const Vector x = Eigen::Map<const Vector>(mesh.points.data(), 3 * mesh.nodeCount());
      writeSkin(*this, breast.frame(), x, skin.triangles, name, "", "restScanSurface", context);
    }
  }
  writeSkin(*this, breast.frame(), s.positions(), skin.triangles,
            expandStagePattern(file(), stageFileStem(s)), stageName(s), "scanSurface", context);
}

SUTURA_REGISTER_COMPONENT(ScanSurfaceExporter, "ScanSurfaceExporter", "exporter",
                          "Writes the skin after a stage as STL in a ScannedBreast's scan frame and unit");

}  // namespace sutura
