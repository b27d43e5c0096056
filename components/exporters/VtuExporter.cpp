#include "components/exporters/VtuExporter.h"

#include <cmath>

#include "components/exporters/ExporterSupport.h"
#include "components/exporters/GeometricProbes.h"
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

void addRunData(VtuWriter& vtu, const MechanicalState& state) {
  const SolveReport& solve = state.results().solve;
  vtu.addFieldInt("converged", state.converged() ? 1 : 0);
  if (!state.converged())
    vtu.addFieldString("NotConverged", solve.message.empty() ? "not converged" : solve.message);
  vtu.addFieldString("stage", stageName(state));
  vtu.addFieldString("solver", solve.solver);
  vtu.addFieldInt("iterations", solve.iterations);
}

}  // namespace

void VtuExporter::run(RunContext& context) {
  const MechanicalState& s = solvedState(*this, stateLink);
  const TetMesh& rest = s.mesh();
  const Vector& x = s.positions();
  const StageResults& results = s.results();
  const VtuEncoding how = encoding();
  const std::string stem = stageFileStem(s);

  VtuWriter volume(rest.points);
  volume.setTetrahedra(rest.tets);
  addNodeData(volume, rest, x);
  // Non-finite or non-positive values mark an infeasible element: written as 0 and flagged,
  // since a VTU must not carry NaN that ParaView would silently show.
  std::vector<double> detF(rest.tetCount(), 0.0), density(rest.tetCount(), 0.0);
  std::vector<int> infeasible(rest.tetCount(), 0);
  for (int t = 0; t < rest.tetCount(); ++t) {
    const double j = t < static_cast<int>(results.tetJacobian.size()) ? results.tetJacobian[t] : NAN;
    const double w =
        t < static_cast<int>(results.tetEnergyDensity.size()) ? results.tetEnergyDensity[t] : 0.0;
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
  addRunData(volume, s);
  volume.write(context.outputFile(expandStagePattern(file(), stem)).string(), how);

  if (surfaceFile().empty()) return;
  const SkinSurface skin = skinSurface(*this, rest, skinRegion);
  if (skin.triangles.empty()) {
    warn("no skin triangles to write; " + surfaceFile() + " skipped");
    return;
  }
  VtuWriter surface(rest.points);
  surface.setTriangles(skin.triangles);
  addNodeData(surface, rest, x);
  std::vector<double> stretch = triangleMaxStretches(rest, x, skin.triangles);
  for (double& v : stretch)
    if (!std::isfinite(v)) v = 0.0;
  surface.addCellScalars("skinStretch", stretch);
  addRunData(surface, s);
  surface.addFieldString("surface", skin.isRegion ? skinRegion() : std::string("boundary"));
  surface.write(context.outputFile(expandStagePattern(surfaceFile(), stem)).string(), how);
}

SUTURA_REGISTER_COMPONENT(
    VtuExporter, "VtuExporter", "exporter",
    "Writes a solved stage as VTU files for ParaView (displacement, regions, det F, energy "
    "density, skin stretch, converged flag)");

}  // namespace sutura
