#include "components/exporters/MetricsExporter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

#include "components/exporters/ExporterSupport.h"
#include "components/exporters/GeometricProbes.h"
#include "components/exporters/GeometryReport.h"
#include "components/exporters/SkinPointFields.h"
#include "framework/core/Scene.h"
#include "framework/io/Json.h"
#include "framework/stage/StageNaming.h"

namespace sutura {
namespace {

// JSON has no NaN or infinity: such a number is written as null.
JsonValue number(double v) { return std::isfinite(v) ? JsonValue(v) : JsonValue(nullptr); }
JsonValue vec3(const Vec3& v) { return JsonValue(JsonArray{number(v.x()), number(v.y()), number(v.z())}); }

std::string format(const char* pattern, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, a);
  return buffer;
}
std::string mm(double metres) { return format("%.2f mm", metres * 1e3); }
std::string mm3(const Vec3& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.2f, %.2f, %.2f) mm", v.x() * 1e3, v.y() * 1e3, v.z() * 1e3);
  return buffer;
}

// The region `name` of `kind` when the mesh has it; nullptr when it does not and the field
// kept its default; an error on `field` otherwise.
const Region* optionalRegion(const Component& owner, const TetMesh& mesh, const BaseData& field,
                             const std::string& name, RegionKind kind) {
  if (name.empty() || (!mesh.hasRegion(name) && !field.isSet())) return nullptr;
  return &requireRegion(owner, mesh, field, name, kind);
}

}  // namespace

void MetricsExporter::init() {
  if (!(projectionDirection().norm() > 0))
    fail(projectionDirection, "the projection direction must not be zero");
  for (const MechanicalState* state : selectedStates()) {
    const TetMesh* mesh = meshAtInit(state);
    if (!mesh) continue;
    for (const std::string& name : curves()) requireRegion(*this, *mesh, curves, name, RegionKind::Curve);
    optionalRegion(*this, *mesh, apexRegion, apexRegion(), RegionKind::Points);
    optionalRegion(*this, *mesh, skinRegion, skinRegion(), RegionKind::Surface);
  }
}

std::vector<const MechanicalState*> MetricsExporter::selectedStates() const {
  std::vector<const MechanicalState*> all;
  if (node() && node()->scene()) {
    for (Component* c : node()->scene()->components())
      if (auto* s = dynamic_cast<const MechanicalState*>(c)) all.push_back(s);
  }
  if (stages().empty()) return all;
  std::vector<const MechanicalState*> chosen;
  std::vector<std::string> known;
  for (const auto* s : all) known.push_back(stageName(*s));
  for (const std::string& wanted : stages()) {
    auto it = std::find_if(all.begin(), all.end(),
                           [&](const MechanicalState* s) { return stageName(*s) == wanted; });
    if (it == all.end())
      fail(stages, "no stage '" + wanted + "' in the scene" + didYouMean(wanted, known) +
                       (known.empty() ? " (the scene has no MechanicalState)" : ""));
    chosen.push_back(*it);
  }
  return chosen;
}

namespace {

// "energy": the total and each term's part.
void writeEnergy(JsonObject& energy, const StageResults& r) {
  energy.set("total", number(r.totalEnergy));
  JsonArray terms;
  for (const TermEnergy& t : r.energies) {
    JsonObject e;
    e.set("term", t.label);
    e.set("component", t.component);
    e.set("energy", number(t.energy));
    terms.emplace_back(std::move(e));
  }
  energy.set("terms", std::move(terms));
}

// "constraints": the largest residual, and each constraint component's summary.
void writeConstraints(JsonObject& constraints, const StageResults& r) {
  constraints.set("maxResidual", number(r.constraints.maxResidual));
  JsonArray perComponent;
  for (const ComponentResidual& c : r.constraints.perComponent) {
    JsonObject e;
    e.set("component", c.component);
    e.set("nodes", c.nodes);
    e.set("conditions", c.conditions);
    e.set("dropped", c.dropped);
    e.set("maxResidual", number(c.maxResidual));
    perComponent.emplace_back(std::move(e));
  }
  constraints.set("components", std::move(perComponent));
}

}  // namespace

JsonObject MetricsExporter::stageMetrics(const MechanicalState& state,
                                         std::vector<std::string>& lines) const {
  const TetMesh& rest = state.mesh();
  const Vector& x = state.positions();
  const StageResults& r = state.results();
  const std::string stage = stageName(state);
  JsonObject m;
  m.set("state", state.path());
  m.set("converged", state.converged());
  const std::string upstream = upstreamWarning(state);
  m.set("startsFromUnconverged", !upstream.empty());
  if (!upstream.empty()) m.set("warning", upstream);
  m.set("startedFrom", r.startedFrom.empty() ? std::string("its initial guess") : r.startedFrom);
  m.set("solver", r.solve.solver);
  m.set("message", r.solve.message);
  m.set("iterations", r.solve.iterations);
  m.set("factorizations", static_cast<int>(r.solve.factorizations));
  m.set("residualNorm", number(r.solve.residualNorm));
  JsonObject& time = m.child("seconds");
  time.set("setup", number(r.setupSeconds));
  time.set("solve", number(r.solve.seconds));
  time.set("assembly", number(r.solve.assemblySeconds));
  time.set("linearSolves", number(r.solve.linearSolveSeconds));
  time.set("linearSetup", number(r.solve.linearSetupSeconds));
  if (!r.solve.linearSolver.empty()) {
    // The Newton systems' solver: its kind (auto resolved), factorisations or AMG setups, CG
    // iterations and its own size (nonzeros of the factor, or of the AMG hierarchy).
    JsonObject& linear = m.child("linearSolver");
    linear.set("kind", r.solve.linearSolver);
    linear.set("setups", static_cast<int>(r.solve.factorizations));
    linear.set("krylovIterations", static_cast<int>(r.solve.krylovIterations));
    linear.set("nonzeros", number(double(r.solve.linearSolverNonzeros)));
    linear.set("megabytes", number(double(r.solve.linearSolverNonzeros) * 12.0 / (1024.0 * 1024.0)));
  }
  if (r.solve.localSweeps > 0) {
    // Newton steps on small blocks between the global iterations (trust region's local
    // relaxation): not counted in "iterations".
    JsonObject& local = m.child("localRelaxation");
    local.set("sweeps", static_cast<int>(r.solve.localSweeps));
    local.set("seconds", number(r.solve.localSeconds));
  }
  m.set("peakResidentMiB", number(r.peakResidentMiB));
  m.set("nodes", rest.nodeCount());
  m.set("tetrahedra", rest.tetCount());
  m.set("unknowns", r.unknowns);

  const double before = rest.totalVolume(), after = deformedVolume(rest, x);
  JsonObject& volume = m.child("volume");
  volume.set("before", number(before));
  volume.set("after", number(after));
  volume.set("change", number(after - before));
  volume.set("relativeChange", number(before > 0 ? (after - before) / before : 0.0));

  writeEnergy(m.child("energy"), r);
  writeConstraints(m.child("constraints"), r);
  m.set("minDetF", number(r.minJacobian));
  m.set("initialGuessResidual", number(r.initialGuessResidual));

  char line[256];
  std::snprintf(line, sizeof line, "%-16s %-4s %5d %8.2f  %11.4e  %10.2f  %+8.3f%%  %8.4f  %9.2e",
                stage.c_str(), state.converged() ? "yes" : "NO", r.solve.iterations,
                r.setupSeconds + r.solve.seconds, r.totalEnergy, after * 1e6,
                before > 0 ? 100 * (after - before) / before : 0.0, r.minJacobian, r.constraints.maxResidual);
  lines.push_back(line);

  JsonObject& probes = m.child("probes");
  apexProbe(rest, x, probes, lines);
  projectionProbe(rest, x, probes, lines);
  curveProbes(rest, x, probes, lines);
  skinProbe(rest, x, probes, lines);
  if (const auto* fields = dynamic_cast<const SkinPointFields*>(state.topology.get()))
    skinFieldRanges(*fields, rest, x, m, lines);
  if (!state.converged()) lines.push_back("    NOT CONVERGED: " + r.solve.message);
  if (!upstream.empty()) lines.push_back("    WARNING: " + upstream + ": its start is not an equilibrium");
  return m;
}

// The apex region's centre: where it went.
void MetricsExporter::apexProbe(const TetMesh& rest, const Vector& x, JsonObject& probes,
                                std::vector<std::string>& lines) const {
  if (const Region* apex = optionalRegion(*this, rest, apexRegion, apexRegion(), RegionKind::Points)) {
    const Vec3 p0 = regionCentre(rest.positions(), *apex), p = regionCentre(x, *apex);
    JsonObject a;
    a.set("region", apexRegion());
    a.set("restPosition", vec3(p0));
    a.set("position", vec3(p));
    a.set("displacement", vec3(p - p0));
    a.set("displacementNorm", number((p - p0).norm()));
    probes.set("apex", std::move(a));
    lines.push_back("    apex '" + apexRegion() + "' at " + mm3(p) + ", moved " + mm((p - p0).norm()) +
                    " from the stage's rest shape");
  }
}

// The furthest extent of the body along the projection direction, before and after.
void MetricsExporter::projectionProbe(const TetMesh& rest, const Vector& x, JsonObject& probes,
                                      std::vector<std::string>& lines) const {
  const Vec3 d = projectionDirection().normalized();
  const Eigen::Map<const Eigen::Matrix3Xd> solved(x.data(), 3, rest.nodeCount());
  const double value = rest.nodeCount() ? (d.transpose() * solved).maxCoeff() : 0.0;
  const double restValue = rest.nodeCount() ? (d.transpose() * rest.points).maxCoeff() : 0.0;
  JsonObject pr;
  pr.set("direction", vec3(d));
  pr.set("rest", number(restValue));
  pr.set("value", number(value));
  pr.set("change", number(value - restValue));
  probes.set("projection", std::move(pr));
  lines.push_back("    projection " + mm(value) + " (rest " + mm(restValue) + ")");
}

// Length, chord and straightness of the named curves (default: every curve region).
void MetricsExporter::curveProbes(const TetMesh& rest, const Vector& x, JsonObject& probes,
                                  std::vector<std::string>& lines) const {
  std::vector<std::string> curveNames = curves();
  if (curveNames.empty())
    for (const auto& [name, region] : rest.regions)
      if (region.kind == RegionKind::Curve) curveNames.push_back(name);
  JsonObject curveMetrics;
  for (const std::string& name : curveNames) {
    const Region& region = requireRegion(*this, rest, curves, name, RegionKind::Curve);
    const CurveProbe c = probeCurve(rest, x, region);
    JsonObject e;
    e.set("restLength", number(c.restLength));
    e.set("length", number(c.length));
    e.set("chordLength", number(c.chordLength));
    e.set("maxChordDeviation", c.maxChordDeviation ? number(*c.maxChordDeviation) : JsonValue(nullptr));
    curveMetrics.set(name, std::move(e));
    if (!curves().empty())  // every curve of a mesh can be many lines: only the named ones
      lines.push_back(
          "    curve '" + name + "' length " + mm(c.length) + " (rest " + mm(c.restLength) + ")" +
          (c.maxChordDeviation ? ", off straight by " + mm(*c.maxChordDeviation) : std::string()));
  }
  probes.set("curves", std::move(curveMetrics));
}

// The largest principal stretch of the skin region's triangles.
void MetricsExporter::skinProbe(const TetMesh& rest, const Vector& x, JsonObject& probes,
                                std::vector<std::string>& lines) const {
  if (const Region* skin = optionalRegion(*this, rest, skinRegion, skinRegion(), RegionKind::Surface)) {
    const std::vector<double> s = triangleMaxStretches(rest, x, skin->triangles);
    const double maxStretch = s.empty() ? 1.0 : *std::max_element(s.begin(), s.end());
    JsonObject e;
    e.set("region", skinRegion());
    e.set("maxStretch", number(maxStretch));
    probes.set("skin", std::move(e));
    lines.push_back("    max skin stretch " + format("%.4f", maxStretch) + " on '" + skinRegion() + "'");
  }
}

// The range over the skin's nodes of each per-node quantity the mesh provider knows.
void MetricsExporter::skinFieldRanges(const SkinPointFields& fields, const TetMesh& rest, const Vector& x,
                                      JsonObject& stage, std::vector<std::string>& lines) const {
  const Region* skin = optionalRegion(*this, rest, skinRegion, skinRegion(), RegionKind::Surface);
  if (!skin) return;
  std::vector<char> onSkin(rest.nodeCount(), 0);
  for (const auto& t : skin->triangles)
    for (int v : t) onSkin[v] = 1;
  JsonObject ranges;
  for (const SkinPointField& f : fields.skinPointFields(x)) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int v = 0; v < rest.nodeCount(); ++v)
      if (onSkin[v]) lo = std::min(lo, f.values[v]), hi = std::max(hi, f.values[v]);
    if (!(lo <= hi)) continue;
    JsonObject range;
    range.set("min", number(lo));
    range.set("max", number(hi));
    range.set("unit", f.unit);
    ranges.set(f.name, std::move(range));
    if (f.unit == "m")
      lines.push_back("    " + f.name + " on '" + skinRegion() + "' from " + mm(lo) + " to " + mm(hi));
  }
  stage.set("skinFields", std::move(ranges));
}

JsonObject MetricsExporter::geometryReports(std::vector<std::string>& lines) const {
  JsonObject geometry;
  if (!node() || !node()->scene()) return geometry;
  for (Component* c : node()->scene()->components()) {
    const auto* report = dynamic_cast<const GeometryReport*>(c);
    if (!report) continue;
    const std::string key = c->settingPath();
    JsonObject quantities;
    std::string line = "geometry '" + key + "':";
    const char* separator = " ";
    for (const ReportedQuantity& q : report->reportedQuantities()) {
      quantities.set(q.name, number(q.value));
      // metrics.json keeps SI; the summary shows volumes in mL, the unit of the docs and the table above.
      const bool volume = q.unit == "m^3";
      const double shown = volume ? q.value * 1e6 : q.value;
      const std::string unit = volume ? "mL" : q.unit;
      char value[160];
      std::snprintf(value, sizeof value, "%s%s %.4g%s%s", separator, q.name.c_str(), shown,
                    unit.empty() ? "" : " ", unit.c_str());
      line += value;
      separator = ", ";
    }
    geometry.set(key, std::move(quantities));
    lines.push_back(line);
  }
  return geometry;
}

void MetricsExporter::run(RunContext& context) {
  const std::vector<const MechanicalState*> states = selectedStates();
  JsonObject metrics;
  metrics.set("program", std::string("sutura ") + SUTURA_VERSION);
  const Scene* scene = node() ? node()->scene() : nullptr;
  metrics.set("scene", scene ? scene->file() : std::string());
  bool allConverged = true;
  std::vector<std::string> lines;
  JsonObject stageObjects;
  for (const MechanicalState* s : states) {
    if (!s->solved()) {
      warn("stage " + stageName(*s) +
           " was not solved (it comes after this exporter, or the run stopped before it)");
      continue;
    }
    allConverged = allConverged && s->converged();
    stageObjects.set(stageName(*s), JsonValue(stageMetrics(*s, lines)));
  }
  metrics.set("converged", allConverged && context.converged());
  metrics.set("stages", std::move(stageObjects));
  std::vector<std::string> geometryLines;
  metrics.set("geometry", geometryReports(geometryLines));
  writeTextFile(context.outputFile(file()), toJson(JsonValue(std::move(metrics))) + "\n");
  context.recordOutput({"", "metrics", file()});

  if (!summaryField()) return;
  std::cout
      << "\n"
      << (scene && !scene->file().empty() ? scene->file() : std::string("scene")) << ": " << file() << "\n"
      << "stage            conv  iter  time[s]  energy[J]    volume[mL]  vol.chg  detF(tet)  constr[m]\n";
  for (const std::string& l : lines) std::cout << l << '\n';
  for (const std::string& l : geometryLines) std::cout << l << '\n';
  std::cout.flush();
}

SUTURA_REGISTER_COMPONENT(
    MetricsExporter, "MetricsExporter", "exporter",
    "Writes metrics.json (volumes, energies, residuals, iterations, apex, projection, curve "
    "lengths, skin stretch per stage) and prints a summary");

}  // namespace sutura
