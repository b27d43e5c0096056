#include "components/scan/ScanSurfaceExporter.h"

#include <filesystem>

#include "components/exporters/ExporterSupport.h"
#include "framework/stage/StageNaming.h"

namespace sutura {
namespace {

// "x_skin_scan.stl" -> "x_skin_scan.ply": the known extension replaced, else appended.
std::string withExtension(const std::string& name, scan::SurfaceFormat format) {
  const std::filesystem::path p(name);
  const std::string stem = scan::surfaceFormatNamed(p.extension().string().substr(p.has_extension() ? 1 : 0))
                               ? p.stem().string()
                               : p.filename().string();
  return (p.parent_path() / (stem + "." + scan::surfaceFormatExtension(format))).string();
}

void writeSkin(const Component& exporter, const std::vector<scan::SurfaceFormat>& formats,
               const ScannedBreast& breast, const Vector& x, const std::vector<std::array<int, 3>>& triangles,
               const std::string& name, const std::string& stage, const std::string& kind,
               RunContext& context) {
  const scan::ScanFrame& frame = breast.frame();
  // The skin's nodes only, in the mesh's order.
  std::vector<int> index(x.size() / 3, -1), nodes;
  for (const auto& t : triangles)
    for (int v : t) index[v] = 0;
  for (size_t v = 0; v < index.size(); ++v)
    if (index[v] == 0) {
      index[v] = static_cast<int>(nodes.size());
      nodes.push_back(static_cast<int>(v));
    }
  std::vector<Vec3> points(nodes.size());
  for (size_t v = 0; v < nodes.size(); ++v) points[v] = frame.toScan(nodeOf(x, nodes[v]));
  std::vector<std::array<int, 3>> local(triangles.size());
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) local[t][c] = index[triangles[t][c]];
  scan::VertexScalar distance{"signed_distance_to_scan", {}};
  for (scan::SurfaceFormat f : formats)
    if (f == scan::SurfaceFormat::Ply && distance.values.empty()) {
      for (const SkinPointField& field : breast.skinPointFields(x))
        if (field.name == "signedDistanceToScan")
          for (int v : nodes) distance.values.push_back(field.values[v] / frame.scale);
    }
  for (scan::SurfaceFormat f : formats) {
    const std::string file = withExtension(name, f);
    const std::string path = context.outputFile(file).string();
    std::string header = "sutura " + stage + " skin, scan frame and unit";
    if (f == scan::SurfaceFormat::Ply)
      header += "; signed_distance_to_scan: to the nearest point of the scan, scan unit, + outside";
    try {
      scan::writeSurface(
          path, f, points, local, header,
          f == scan::SurfaceFormat::Ply && distance.values.size() == points.size() ? &distance : nullptr);
    } catch (const std::runtime_error& e) {
      exporter.fail(e.what());
    }
    context.recordOutput({stage, kind, file});
  }
}

}  // namespace

void ScanSurfaceExporter::init() {
  requireEarlierState(*this, stateLink, kExporterAfterState);
  formats_.clear();
  for (const std::string& name : format()) {
    const auto f = scan::surfaceFormatNamed(name);
    if (!f) fail(format, "unknown format '" + name + "' (allowed: stl, ply, obj)");
    formats_.push_back(*f);
  }
  if (formats_.empty()) {
    const std::filesystem::path p(file());
    const auto f =
        p.has_extension() ? scan::surfaceFormatNamed(p.extension().string().substr(1)) : std::nullopt;
    if (!f) fail(file, "ends in neither .stl, .ply nor .obj: give the format (format=\"stl\")");
    formats_.push_back(*f);
  }
}

void writeScanSkinFiles(const Component& owner, const std::vector<scan::SurfaceFormat>& formats,
                        const ScannedBreast& breast, const MechanicalState& s,
                        const std::vector<std::array<int, 3>>& skinTriangles, const std::string& filePattern,
                        const std::string& restPattern, RunContext& context) {
  if (formats.empty()) return;
  // Only the formats whose file this run has not written yet (another exporter may have).
  auto missing = [&](const std::string& name) {
    std::vector<scan::SurfaceFormat> left;
    for (scan::SurfaceFormat f : formats)
      if (!context.hasOutput(withExtension(name, f))) left.push_back(f);
    return left;
  };
  if (!restPattern.empty() && !s.restFrom && s.topology.get()) {
    const auto* meshComponent = dynamic_cast<const Component*>(s.topology.get());
    const std::string name = expandStagePattern(restPattern, meshComponent ? meshComponent->name() : "mesh");
    const auto left = missing(name);
    if (!left.empty()) {
      const TetMesh& mesh = s.topology->mesh();
      const Vector x = Eigen::Map<const Vector>(mesh.points.data(), 3 * mesh.nodeCount());
      writeSkin(owner, left, breast, x, skinTriangles, name, "", "restScanSurface", context);
    }
  }
  const std::string name = expandStagePattern(filePattern, stageFileStem(s));
  const auto left = missing(name);
  if (!left.empty())
    writeSkin(owner, left, breast, s.positions(), skinTriangles, name, stageName(s), "scanSurface", context);
}

void ScanSurfaceExporter::run(RunContext& context) {
  const MechanicalState& s = solvedState(*this, stateLink);
  const SkinSurface skin = skinSurface(*this, s.mesh(), skinRegion);
  writeScanSkinFiles(*this, formats_, *scanLink.get(), s, skin.triangles, file(), restFile(), context);
}

SUTURA_REGISTER_COMPONENT(
    ScanSurfaceExporter, "ScanSurfaceExporter", "exporter",
    "Writes the skin after a stage as STL, PLY or OBJ in a ScannedBreast's scan frame and unit");

}  // namespace sutura
