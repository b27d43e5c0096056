#include "tools/study/StudyRun.h"

#include "framework/stage/CoarseLevel.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "components/exporters/GeometricProbes.h"
#include "framework/base/Error.h"
#include "framework/core/Scene.h"
#include "framework/core/SceneLoader.h"
#include "framework/stage/MechanicalState.h"
#include "framework/stage/StageNaming.h"

namespace sutura::study {
namespace {

std::string readText(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The studies read the states directly: the file exporters (VTU, SVG, metrics.json and its
// stdout summary) would only cost time. Comments are left alone (a commented-out element
// is not matched because it is not an element: we only remove self-closing elements).
std::string withoutExporters(const std::string& xml) {
  static const std::regex exporter(R"(<(VtuExporter|SvgViewExporter|MetricsExporter)\b[^>]*/>)");
  return std::regex_replace(xml, exporter, "");
}

// Each solver element replaced by `element`, keeping only the attributes every solver has
// with the same meaning (name and the tolerances; maxIterations differs in scale between
// Newton and the first-order solvers, a strategy belongs to one solver).
std::string withSolver(const std::string& xml, const std::string& element) {
  static const std::regex solver(
      R"(<(KinsolSolver|DynamicRelaxationSolver|ConjugateGradientSolver)\b([^>]*?)/>)");
  static const std::regex attribute(R"re(\b(name|forceTolerance|stepTolerance)\s*=\s*"[^"]*")re");
  std::string out;
  auto begin = std::sregex_iterator(xml.begin(), xml.end(), solver);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    out += xml.substr(last, m.position() - last) + "<" + element;
    const std::string attributes = m[2].str();
    for (auto a = std::sregex_iterator(attributes.begin(), attributes.end(), attribute);
         a != std::sregex_iterator(); ++a)
      out += " " + a->str();
    out += "/>";
    last = m.position() + m.length();
  }
  return out + xml.substr(last);
}

// Silences std::cout and std::cerr while alive (solver progress, summaries).
class QuietStreams {
 public:
  QuietStreams() : out_(std::cout.rdbuf(null_.rdbuf())), err_(std::cerr.rdbuf(null_.rdbuf())) {}
  ~QuietStreams() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }

 private:
  std::ostringstream null_;
  std::streambuf* out_;
  std::streambuf* err_;
};

std::optional<CurveNumbers> curve(const TetMesh& rest, const Vector& x, const std::string& name) {
  if (!rest.hasRegion(name) || rest.region(name).kind != RegionKind::Curve) return std::nullopt;
  const CurveProbe p = probeCurve(rest, x, rest.region(name));
  return CurveNumbers{p.length, p.maxChordDeviation.value_or(0.0)};
}

std::optional<Vec3> meanDisplacementInBall(const TetMesh& rest, const Vector& x, const Vec3& centre,
                                           double radius) {
  const Eigen::Map<const Eigen::Matrix3Xd> solved(x.data(), 3, rest.nodeCount());
  double volume = 0;
  Vec3 sum = Vec3::Zero();
  for (int t = 0; t < rest.tetCount(); ++t) {
    Vec3 centroid = Vec3::Zero(), u = Vec3::Zero();
    for (int n : rest.tets[t]) {
      centroid += 0.25 * rest.points.col(n);
      u += 0.25 * (solved.col(n) - rest.points.col(n));
    }
    if ((centroid - centre).norm() >= radius) continue;
    const double v = rest.tetVolume(t);
    volume += v;
    sum += v * u;
  }
  if (!(volume > 0)) return std::nullopt;
  return Vec3(sum / volume);
}

StageNumbers numbersOf(const MechanicalState& state) {
  StageNumbers s;
  const TetMesh& rest = state.mesh();
  const Vector& x = state.positions();
  const StageResults& r = state.results();
  s.name = stageName(state);
  s.converged = state.converged();
  s.message = r.solve.message;
  s.iterations = r.solve.iterations;
  s.seconds = r.setupSeconds + r.solve.seconds;
  s.setupSeconds = r.setupSeconds;
  s.solveSeconds = r.solve.seconds;
  s.assemblySeconds = r.solve.assemblySeconds;
  s.linearSeconds = r.solve.linearSolveSeconds;
  s.factorizations = r.solve.factorizations;
  s.unknowns = r.unknowns;
  s.nodes = rest.nodeCount();
  s.tets = rest.tetCount();
  if (rest.hasRegion("apex")) {
    s.hasApex = true;
    s.apexRest = regionCentre(rest.positions(), rest.region("apex"));
    s.apex = regionCentre(x, rest.region("apex"));
    s.apexBallDisplacement = meanDisplacementInBall(rest, x, s.apexRest, StageNumbers::kApexBallRadius);
  }
  const Eigen::Map<const Eigen::Matrix3Xd> solved(x.data(), 3, rest.nodeCount());
  s.projection = rest.nodeCount() ? solved.row(1).maxCoeff() : 0.0;
  s.sutureLeft = curve(rest, x, "sutureLeft");
  s.sutureRight = curve(rest, x, "sutureRight");
  s.volumeBefore = rest.totalVolume();
  s.volumeAfter = deformedVolume(rest, x);
  s.minDetF = r.minJacobian;
  s.energy = r.totalEnergy;
  s.positions = x;
  s.restPositions = rest.positions();
  return s;
}

}  // namespace

bool RunResult::converged() const {
  if (!loaded || stages.empty()) return false;
  for (const auto& s : stages)
    if (!s.converged) return false;
  return true;
}

const StageNumbers* RunResult::stage(const std::string& name) const {
  for (const auto& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

std::string solverElementFor(const std::string& shortName) {
  if (shortName.empty()) return "";
  if (shortName == "kinsol") return "KinsolSolver";
  if (shortName == "dr") return "DynamicRelaxationSolver";
  if (shortName == "cg") return "ConjugateGradientSolver";
  throw std::invalid_argument("unknown solver '" + shortName + "' (kinsol, dr, cg)");
}

RunResult runStudyScene(const RunRequest& request, const std::string& label) {
  RunResult result;
  result.label = label;
  const auto start = std::chrono::steady_clock::now();
  std::filesystem::path temp;
  try {
    std::string xml = withoutExporters(readText(request.scene));
    if (!request.solverElement.empty()) xml = withSolver(xml, request.solverElement);
    LoadOptions options;
    for (const auto& o : request.overrides) options.overrides.push_back(parseFieldOverride(o));
    std::unique_ptr<Scene> scene = loadSceneFromString(xml, request.scene, options);
    scene->setFile(request.scene);
    temp = std::filesystem::temp_directory_path() /
           ("sutura-study-" + std::to_string(::getpid()) + "-" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    std::filesystem::create_directories(temp);
    RunContext context(temp, scene->messages(), false);
    {
      QuietStreams quiet;
      scene->link();
      scene->init();
      if (!request.coarse.empty()) {
        std::vector<CoarseLevel> levels;
        for (const auto& text : request.coarse) levels.push_back(coarseLevelFor(text, *scene));
        solveCoarseLevels(request.scene, options, levels, *scene, {});
      }
      scene->run(context);
    }
    bool first = true;
    for (Component* c : scene->components()) {
      auto* state = dynamic_cast<MechanicalState*>(c);
      if (!state || !state->solved()) continue;
      if (first) result.originalMesh = state->mesh();
      first = false;
      result.stages.push_back(numbersOf(*state));
    }
    result.loaded = true;
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  if (!temp.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(temp, ignored);
  }
  result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::string status = !result.loaded       ? "ERROR: " + result.error
                       : result.converged() ? "converged"
                                            : "NOT converged";
  if (result.loaded)
    for (const auto& s : result.stages)
      if (!s.converged) status += " (" + s.name + ": " + s.message.substr(0, 80) + ")";
  std::fprintf(stderr, "sutura-study: %-52s %6.2f s  %s\n", label.c_str(), result.wallSeconds,
               status.c_str());
  return result;
}

}  // namespace sutura::study
