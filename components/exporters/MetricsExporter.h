#pragma once
// <MetricsExporter>: metrics.json with the numbers of every solved stage, and a one-screen
// summary on stdout (volumes in mL; "moved" is from the stage's own rest shape, which for a
// stage resting on an earlier one is that stage's solution). metrics.json is in SI units.
//
//   <MetricsExporter/>                                   every stage of the scene
//   <MetricsExporter stages="gravity" apexRegion="A"/>   one stage, another apex point
//
// Per stage: volume before (rest) and after (solved), energies per term, constraint
// residuals per component, iterations, times, min det F (minDetF: over the tetrahedra;
// the solver log's "min detF(all terms)" also counts other terms' elements, e.g. skin
// triangles), converged, startsFromUnconverged (and a warning) when an earlier stage this
// one starts from did not converge; and geometric probes
// on regions the scene names (the fields below; their defaults are common region names,
// skipped when the mesh does not have them, an error when given explicitly and missing):
// the apex point's position and displacement, the projection (largest coordinate along
// `projectionDirection`, max y by default: y is anterior, y = 0 the trunk plane), each
// curve's length and largest deviation from its chord, the largest skin stretch.
// Top-level "geometry": for every component implementing GeometryReport (GeometryReport.h),
// keyed by its path without the leading '/', its named scalar quantities (SI units), e.g. a
// generator's exact volumes ("geometry": {"breast": {"removedVolume": ...}}).
#include "framework/core/Component.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {

class SkinPointFields;

class JsonObject;

class MetricsExporter : public Component {
 public:
  Data<std::string> file{this, "file", "metrics.json", "File name in the output folder", NonEmpty()};
  Data<std::vector<std::string>> stages{this, "stages", std::vector<std::string>{},
                                        "Stages to report, by stage name (the state's node path without the "
                                        "leading '/'; empty: every MechanicalState of the scene)"};
  Data<std::string> apexRegion{
      this, "apexRegion", "apex",
      "Points region whose position and displacement are reported (its mean when it has "
      "several nodes)"};
  Data<Vec3> projectionDirection{this, "projectionDirection", Vec3(0, 1, 0),
                                 "Projection = largest coordinate of the solved nodes along this direction "
                                 "(default +y, anterior)"};
  Data<std::vector<std::string>> curves{this, "curves", std::vector<std::string>{},
                                        "Curve regions whose length and deviation from a straight line are "
                                        "reported (empty: every curve region)"};
  Data<std::string> skinRegion{this, "skinRegion", "skin",
                               "Surface region whose largest principal stretch is reported"};
  Data<bool> summaryField{this, "summary", true, "Print a one-screen summary on stdout"};

  void init() override;
  void run(RunContext& context) override;

 private:
  std::vector<const MechanicalState*> selectedStates() const;
  JsonObject stageMetrics(const MechanicalState& state, std::vector<std::string>& summaryLines) const;
  // One probe each: its entry in `probes` and its summary line.
  void apexProbe(const TetMesh& rest, const Vector& x, JsonObject& probes,
                 std::vector<std::string>& summaryLines) const;
  void projectionProbe(const TetMesh& rest, const Vector& x, JsonObject& probes,
                       std::vector<std::string>& summaryLines) const;
  void curveProbes(const TetMesh& rest, const Vector& x, JsonObject& probes,
                   std::vector<std::string>& summaryLines) const;
  void skinFieldRanges(const SkinPointFields& fields, const TetMesh& rest, const Vector& x, JsonObject& stage,
                       std::vector<std::string>& lines) const;
  void skinProbe(const TetMesh& rest, const Vector& x, JsonObject& probes,
                 std::vector<std::string>& summaryLines) const;
  // "geometry": the named quantities of every component that implements GeometryReport.h.
  JsonObject geometryReports(std::vector<std::string>& summaryLines) const;
};

}  // namespace sutura
