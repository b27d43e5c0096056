#include "components/exporters/VtuExporter.h"

#include <cmath>

#include "components/exporters/ExporterSupport.h"
#include "components/exporters/GeometricProbes.h"
#include "components/exporters/SkinPointFields.h"
#include "components/exporters/StageOutputSource.h"
#include "framework/base/Progress.h"
#include "framework/io/VtuWriter.h"
#include "framework/stage/StageNaming.h"

namespace sutura {
namespace {

// Node data both files carry: displacement, solved position and node-region tags.
void addNodeData(VtuWriter& vtu, const TetMesh& rest, const Vector& x) {
  const Eigen::Map<const Eigen::Matrix3Xd> solved(x.data(), 3, rest.nodeCount());
  vtu.addPointVectors("displacement", Eigen::Matrix3Xd(solved - rest.points));
  vtu.addPointVectors("position", Eigen::Matrix3Xd(solved));
  for (const auto& [name, region] : rest.regions) {
    if (region.kind == RegionKind::Volume) continue;
    std::vector<int> tag(rest.nodeCount(), 0);
    for (int n : region.nodes) tag[n] = 1;
    vtu.addPointInts("region:" + name, tag);
  }
}

// Field data: numbers only (meshio reads no VTK String arrays). The stage and solver names
// and the solver's message are in metrics.json and results.pvd.
void addRunData(VtuWriter& vtu, bool converged, int iterations, bool upstreamUnconverged) {
  vtu.addFieldInt("converged", converged ? 1 : 0);
  vtu.addFieldInt("iterations", iterations);
  vtu.addFieldInt("startsFromUnconverged", upstreamUnconverged ? 1 : 0);
}

}  // namespace

// What one file pair shows: a rest mesh, its solved positions and the per-tet values.
struct VtuExporter::StageFields {
  const TetMesh* rest = nullptr;
  const Vector* x = nullptr;
  const std::vector<double>* jacobian = nullptr;  // may be shorter than the tets (then: infeasible)
  const std::vector<double>* density = nullptr;
  bool converged = true;
  int iterations = 0;
  bool upstreamUnconverged = false;
  const SkinPointFields* pointFields = nullptr;  // the mesh provider's, when it has any
};

// Writes the volume file `volumeName` and, unless `surfaceName` is empty, the skin file.
// Returns whether the surface file was written.
bool VtuExporter::writeFiles(const StageFields& f, const std::string& volumeName,
                             const std::string& surfaceName, const std::string& stage,
                             const std::string& restKind, RunContext& context) const {
  const TetMesh& rest = *f.rest;
  const Vector& x = *f.x;
  const VtuEncoding how = encoding();
  VtuWriter volume(rest.points);
  volume.setTetrahedra(rest.tets);
  addNodeData(volume, rest, x);
  // Non-finite or non-positive values mark an infeasible element: written as 0 and flagged,
  // since a VTU must not carry NaN that ParaView would silently show.
  std::vector<double> detF(rest.tetCount(), 0.0), density(rest.tetCount(), 0.0);
  std::vector<int> infeasible(rest.tetCount(), 0);
  for (int t = 0; t < rest.tetCount(); ++t) {
    const double j = t < static_cast<int>(f.jacobian->size()) ? (*f.jacobian)[t] : NAN;
    const double w = t < static_cast<int>(f.density->size()) ? (*f.density)[t] : 0.0;
    const bool bad = !(j > 0) || !std::isfinite(j) || !std::isfinite(w);
    infeasible[t] = bad ? 1 : 0;
    detF[t] = std::isfinite(j) ? j : 0.0;
    density[t] = std::isfinite(w) ? w : 0.0;
  }
  volume.addCellScalars("detF", detF);
  volume.addCellScalars("energyDensity", density);
  volume.addCellInts("infeasible", infeasible);
  for (const auto& [name, region] : rest.regions) {
    if (region.kind != RegionKind::Volume) continue;
    std::vector<int> tag(rest.tetCount(), 0);
    for (int t : region.tets) tag[t] = 1;
    volume.addCellInts("region:" + name, tag);
  }
  addRunData(volume, f.converged, f.iterations, f.upstreamUnconverged);
  Progress::event(stage, "writing " + volumeName);
  volume.write(context.outputFile(volumeName).string(), how);
  context.recordOutput({stage, restKind.empty() ? "volume" : restKind, volumeName});

  if (surfaceName.empty()) return false;
  const SkinSurface skin = skinSurface(*this, rest, skinRegion);
  if (skin.triangles.empty()) return false;
  VtuWriter surface(rest.points);
  surface.setTriangles(skin.triangles);
  addNodeData(surface, rest, x);
  std::vector<double> stretch = triangleMaxStretches(rest, x, skin.triangles);
  for (double& v : stretch)
    if (!std::isfinite(v)) v = 0.0;
  surface.addCellScalars("skinStretch", stretch);
  if (f.pointFields)
    for (const SkinPointField& p : f.pointFields->skinPointFields(x))
      surface.addPointScalars(p.name, p.values);
  addRunData(surface, f.converged, f.iterations, f.upstreamUnconverged);
  surface.write(context.outputFile(surfaceName).string(), how);
  context.recordOutput({stage, restKind.empty() ? "surface" : restKind + "Surface", surfaceName});
  return true;
}

void VtuExporter::init() {
  requireEarlierState(*this, stateLink, kExporterAfterState);
  if (const TetMesh* mesh = meshAtInit(stateLink.get()))
    if (!surfaceFile().empty()) skinSurface(*this, *mesh, skinRegion);
}

void VtuExporter::run(RunContext& context) {
  const MechanicalState& s = solvedState(*this, stateLink);
  const TetMesh& rest = s.mesh();
  const StageResults& results = s.results();
  const std::string stem = stageFileStem(s);
  const std::string warning = upstreamWarning(s);
  if (!warning.empty()) warn(stageName(s) + " " + warning + ": its start is not an equilibrium");

  // The mesh the first stage rests on, once per run (results.pvd's first entry): zero
  // displacement, det F 1, no energy, under the same array names as the stages.
  if (!restFile().empty() && !s.restFrom && s.topology.get()) {
    const auto* meshComponent = dynamic_cast<const Component*>(s.topology.get());
    const std::string meshName = meshComponent ? meshComponent->name() : "mesh";
    const std::string restName = expandStagePattern(restFile(), meshName);
    if (!context.hasOutput(restName)) {
      const TetMesh& mesh = s.topology->mesh();
      Vector x = Eigen::Map<const Vector>(mesh.points.data(), 3 * mesh.nodeCount());
      const std::vector<double> ones(mesh.tetCount(), 1.0), zeros(mesh.tetCount(), 0.0);
      StageFields f{&mesh, &x, &ones, &zeros,
                    true,  0,  false, dynamic_cast<const SkinPointFields*>(s.topology.get())};
      std::string restSurface;
      if (!surfaceFile().empty()) {
        restSurface = restName;
        const std::string suffix = ".vtu";
        if (restSurface.size() > suffix.size() &&
            restSurface.compare(restSurface.size() - suffix.size(), suffix.size(), suffix) == 0)
          restSurface.resize(restSurface.size() - suffix.size());
        restSurface += "_skin.vtu";
      }
      writeFiles(f, restName, restSurface, meshName, "rest", context);
    }
  }

  StageFields f{&rest,
                &s.positions(),
                &results.tetJacobian,
                &results.tetEnergyDensity,
                s.converged(),
                results.solve.iterations,
                !warning.empty(),
                dynamic_cast<const SkinPointFields*>(s.topology.get())};
  const std::string surfaceName =
      surfaceFile().empty() ? std::string() : expandStagePattern(surfaceFile(), stem);
  if (!writeFiles(f, expandStagePattern(file(), stem), surfaceName, stageName(s), "", context) &&
      !surfaceName.empty())
    warn("no skin triangles to write; " + surfaceFile() + " skipped");
  if (const auto* source = dynamic_cast<const StageOutputSource*>(s.topology.get()))
    source->writeStageOutputs(s, context);
}

SUTURA_REGISTER_COMPONENT(
    VtuExporter, "VtuExporter", "exporter",
    "Writes a solved stage as VTU files for ParaView (displacement, regions, det F, energy "
    "density, skin stretch, converged flag)");

}  // namespace sutura
