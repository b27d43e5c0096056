// The Python module `sutura`: scenes run from Python, results as numpy arrays and dicts.
//
//   import sutura
//   r = sutura.run("scenes/reduction_symmetric.xml", {"breast.alphaR": 40})
//   r.converged, r["gravity"].positions, r["gravity"].metrics["apex"]["position"]
//
// A thin layer over what `sutura run` does (load, --set overrides, link, init, run, the
// run's index files); bad input raises sutura.InputError carrying file, line, component and
// field, like the program's exit code 1.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "components/exporters/RunIndex.h"
#include "framework/base/Error.h"
#include "framework/base/Progress.h"
#include "framework/core/Factory.h"
#include "framework/core/SceneLoader.h"
#include "framework/io/Json.h"
#include "framework/stage/CoarseLevel.h"
#include "framework/stage/MechanicalState.h"
#include "framework/stage/StageNaming.h"

namespace py = pybind11;
using namespace sutura;

namespace {

py::object inputErrorType;
py::object convergenceErrorType;

// While alive, std::cout and std::cerr go nowhere (quiet runs; messages are kept anyway).
class Silence {
 public:
  explicit Silence(bool on) : on_(on) {
    if (!on_) return;
    mode_ = Progress::mode();
    Progress::setMode(Progress::Mode::Quiet);
    out_ = std::cout.rdbuf(sink_.rdbuf());
    err_ = std::cerr.rdbuf(sink_.rdbuf());
  }
  ~Silence() {
    if (!on_) return;
    Progress::setMode(mode_);
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }

 private:
  bool on_;
  std::ostringstream sink_;
  std::streambuf* out_ = nullptr;
  std::streambuf* err_ = nullptr;
  Progress::Mode mode_ = Progress::Mode::Lines;
};

// A Python value as the text --set would give: numbers at full precision, booleans as
// true/false, sequences separated by spaces.
std::string overrideText(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value);
  if (py::isinstance<py::float_>(value)) return formatDouble(value.cast<double>());
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::sequence>(value) || py::hasattr(value, "__iter__")) {
    std::string text;
    for (const py::handle item : value) text += (text.empty() ? "" : " ") + overrideText(item);
    return text;
  }
  // numpy scalars and the like
  if (py::hasattr(value, "__float__")) return formatDouble(value.cast<double>());
  return py::str(value);
}

LoadOptions loadOptions(const py::object& overrides) {
  LoadOptions options;
  if (overrides.is_none()) return options;
  for (const auto& [key, value] : overrides.cast<py::dict>())
    options.overrides.push_back(parseFieldOverride(key.cast<std::string>() + "=" + overrideText(value)));
  return options;
}

py::object fromJson(const JsonValue& v) {
  switch (v.type()) {
    case JsonValue::Type::Null:
      return py::none();
    case JsonValue::Type::Bool:
      return py::bool_(v.asBool());
    case JsonValue::Type::Integer:
      return py::int_(v.asInteger());
    case JsonValue::Type::Number:
      return py::float_(v.asDouble());
    case JsonValue::Type::String:
      return py::str(v.asString());
    case JsonValue::Type::Array: {
      py::list list;
      for (const JsonValue& item : v.asArray()) list.append(fromJson(item));
      return list;
    }
    case JsonValue::Type::Object: {
      py::dict dict;
      for (const auto& [key, item] : v.asObject().items()) dict[py::str(key)] = fromJson(item);
      return dict;
    }
  }
  return py::none();
}

// Node-major 3N vector or 3 x N columns as an N x 3 array (a copy: results outlive the scene).
py::array_t<double> nodeArray(const double* data, Eigen::Index nodes) {
  py::array_t<double> a({static_cast<py::ssize_t>(nodes), static_cast<py::ssize_t>(3)});
  std::copy(data, data + 3 * nodes, a.mutable_data());
  return a;
}

template <std::size_t K>
py::array_t<int> indexArray(const std::vector<std::array<int, K>>& rows) {
  py::array_t<int> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(K)});
  int* out = a.mutable_data();
  for (const auto& r : rows)
    for (int k : r) *out++ = k;
  return a;
}

py::array_t<int> intArray(const std::vector<int>& values) {
  py::array_t<int> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::dict regionsOf(const TetMesh& mesh) {
  py::dict regions;
  for (const auto& [name, r] : mesh.regions) {
    py::dict d;
    d["kind"] = regionKindName(r.kind);
    d["nodes"] = intArray(r.nodes);
    if (r.kind == RegionKind::Volume) d["tetrahedra"] = intArray(r.tets);
    if (r.kind == RegionKind::Surface) d["triangles"] = indexArray(r.triangles);
    if (r.kind == RegionKind::Curve) d["edges"] = indexArray(r.edges);
    regions[py::str(name)] = d;
  }
  return regions;
}

py::dict historyOf(const SolveReport& solve) {
  const auto n = static_cast<py::ssize_t>(solve.history.size());
  py::array_t<int> iteration(n);
  py::array_t<double> energy(n), residual(n), step(n), minDetF(n), seconds(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const IterationRecord& r = solve.history[i];
    iteration.mutable_data()[i] = r.iteration;
    energy.mutable_data()[i] = r.energy;
    residual.mutable_data()[i] = r.residualNorm;
    step.mutable_data()[i] = r.stepNorm;
    minDetF.mutable_data()[i] = r.minJacobian;
    seconds.mutable_data()[i] = r.elapsedSeconds;
  }
  py::dict h;
  h["iteration"] = iteration;
  h["energy"] = energy;      // J
  h["residual"] = residual;  // max |reduced gradient|, N
  h["step"] = step;          // max |dX|, m
  h["min_detF"] = minDetF;   // smallest det F over all energy terms at that iterate
  h["seconds"] = seconds;
  return h;
}

// One solved stage, everything copied out of the scene.
py::dict stageOf(const MechanicalState& s, const py::dict& stageMetrics) {
  const TetMesh& rest = s.mesh();
  const StageResults& r = s.results();
  py::dict d;
  const std::string name = stageName(s);
  d["name"] = name;
  d["rest"] = nodeArray(rest.points.data(), rest.nodeCount());
  py::array_t<double> positions = nodeArray(s.positions().data(), rest.nodeCount());
  d["positions"] = positions;
  py::array_t<double> displacement = nodeArray(s.positions().data(), rest.nodeCount());
  double* u = displacement.mutable_data();
  for (Eigen::Index i = 0; i < 3 * rest.nodeCount(); ++i) u[i] -= rest.points.data()[i];
  d["displacement"] = displacement;
  d["tetrahedra"] = indexArray(rest.tets);
  d["regions"] = regionsOf(rest);
  d["converged"] = s.converged();
  d["solver"] = r.solve.solver;
  d["message"] = r.solve.message;
  d["iterations"] = r.solve.iterations;
  d["energy"] = r.solve.energy;
  d["residual"] = r.solve.residualNorm;
  d["seconds"] = r.solve.seconds;
  d["history"] = historyOf(r.solve);
  py::array_t<double> detF(static_cast<py::ssize_t>(r.tetJacobian.size()));
  std::copy(r.tetJacobian.begin(), r.tetJacobian.end(), detF.mutable_data());
  d["detF"] = detF;
  d["warning"] = upstreamWarning(s);
  d["metrics"] =
      stageMetrics.contains(name) ? py::object(stageMetrics[py::str(name)]) : py::object(py::dict());
  return d;
}

std::filesystem::path makeTemporaryFolder() {
  std::string pattern = (std::filesystem::temp_directory_path() / "sutura-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder");
  return pattern;
}

// A scene loaded, overridden, linked and initialised (meshes built): what `sutura check`
// does. run() solves it once.
class PyScene {
 public:
  PyScene(const std::string& file, const py::object& overrides, bool quiet) : quiet_(quiet), file_(file) {
    options_ = loadOptions(overrides);
    for (const auto& o : options_.overrides) sets_.push_back(o.text);
    Silence silence(quiet_);
    scene_ = loadScene(file, options_);
    if (!quiet_) scene_->messages().echoTo(&std::cout, &std::cerr);
    scene_->link();
    scene_->init();
  }

  py::dict run(const py::object& out, const py::object& coarse) {
    if (ran_) throw std::runtime_error("this scene was already run; load it again to run it again");
    ran_ = true;
    const std::vector<CoarseLevel> levels = coarseLevels(coarse, *scene_, quiet_);
    const bool keep = !out.is_none();
    const std::filesystem::path folder =
        keep ? std::filesystem::path(py::str(out).cast<std::string>()) : makeTemporaryFolder();
    std::filesystem::create_directories(folder);
    RunContext context(folder, scene_->messages(), false);
    {
      Silence silence(quiet_);
      py::gil_scoped_release unlocked;
      if (!levels.empty()) {
        CoarseLevelHooks hooks;
        if (!quiet_) {
          hooks.say = [](const std::string& line) { std::cout << "sutura: " << line << '\n'; };
          hooks.loaded = [](Scene& level) { level.messages().echoTo(&std::cout, &std::cerr); };
        }
        solveCoarseLevels(file_, options_, levels, *scene_, hooks);
      }
      scene_->run(context);
      writeRunIndex(*scene_, context);
    }
    py::dict result;
    py::dict metrics;
    for (const OutputRecord& o : context.outputs())
      if (o.kind == "metrics" && metrics.empty()) {
        std::ifstream in(folder / o.file);
        std::stringstream text;
        text << in.rdbuf();
        metrics = fromJson(parseJson(text.str())).cast<py::dict>();
      }
    py::dict stageMetrics = metrics.contains("stages") ? metrics["stages"].cast<py::dict>() : py::dict();
    py::list stages;
    for (Component* c : scene_->components())
      if (auto* s = dynamic_cast<MechanicalState*>(c); s && s->solved())
        stages.append(stageOf(*s, stageMetrics));
    result["stages"] = stages;
    result["metrics"] = metrics;
    result["converged"] = context.converged();
    result["not_converged"] = context.notConvergedReasons();
    result["messages"] = messages();
    result["overrides"] = sets_;
    py::list levelTexts;
    for (const CoarseLevel& level : levels) levelTexts.append(level.text);
    result["coarse_levels"] = levelTexts;
    result["output"] =
        keep ? py::object(py::str(std::filesystem::absolute(folder).string())) : py::object(py::none());
    if (!keep) {
      std::error_code ec;
      std::filesystem::remove_all(folder, ec);
    }
    return result;
  }

  py::list messages() const {
    py::list list;
    for (const Message& m : scene_->messageList()) {
      py::dict d;
      d["severity"] = severityName(m.severity);
      d["text"] = m.text;
      d["file"] = m.where.file;
      d["line"] = m.where.line;
      d["component"] = m.component;
      list.append(d);
    }
    return list;
  }

  std::vector<std::string> stageNames() const {
    std::vector<std::string> names;
    for (Component* c : scene_->components())
      if (auto* s = dynamic_cast<MechanicalState*>(c)) names.push_back(stageName(*s));
    return names;
  }

 private:
  // coarse: "default" (as `sutura run` without --coarse), None or "none", "auto", one
  // {'path.field': value} dict, or a list of them, coarsest first.
  static std::vector<CoarseLevel> coarseLevels(const py::object& coarse, const Scene& fine, bool quiet) {
    std::vector<CoarseLevel> levels;
    if (coarse.is_none()) return levels;
    if (py::isinstance<py::str>(coarse)) {
      const std::string text = coarse.cast<std::string>();
      if (text == "none") return levels;
      if (text == "auto") {
        levels.push_back(automaticCoarseLevel(fine));
        return levels;
      }
      if (text != "default")
        throw InputError("coarse: 'default', 'none', 'auto', a dict of overrides or a list of them, not '" +
                         text + "'");
      DefaultCoarseLevels automatic = defaultCoarseLevels(fine);
      if (!quiet && !automatic.note.empty()) std::cout << "sutura: " << automatic.note << '\n';
      return std::move(automatic.levels);
    }
    py::list items;
    if (py::isinstance<py::dict>(coarse))
      items.append(coarse);
    else
      items = py::list(coarse);
    for (const py::handle item : items) {
      CoarseLevel level;
      level.overrides = loadOptions(py::reinterpret_borrow<py::object>(item)).overrides;
      if (level.overrides.empty()) throw InputError("a coarse level names no field to override");
      for (const auto& o : level.overrides) level.text += (level.text.empty() ? "" : ";") + o.text;
      levels.push_back(std::move(level));
    }
    return levels;
  }

  bool quiet_;
  std::string file_;
  LoadOptions options_;
  std::vector<std::string> sets_;
  std::unique_ptr<Scene> scene_;
  bool ran_ = false;
};

void raiseInputError(const InputError& e) {
  py::object error = inputErrorType(py::str(e.what()));
  error.attr("message") = e.message();
  error.attr("file") = e.where().file.empty() ? py::object(py::none()) : py::object(py::str(e.where().file));
  error.attr("line") = e.where().line > 0 ? py::object(py::int_(e.where().line)) : py::object(py::none());
  error.attr("component") =
      e.component().empty() ? py::object(py::none()) : py::object(py::str(e.component()));
  error.attr("field") = e.field().empty() ? py::object(py::none()) : py::object(py::str(e.field()));
  PyErr_SetObject(inputErrorType.ptr(), error.ptr());
}

// The Python side of results: attribute access on the dicts the C++ side builds.
const char* kPythonHelpers = R"PY(
class Stage(dict):
    """One solved stage: name, rest and positions (N x 3, m), displacement, tetrahedra
    (M x 4), regions (name -> dict of kind, nodes, tetrahedra/triangles/edges), converged,
    solver, message, iterations, energy (J), residual (N), history (per iteration: energy,
    residual, step, min_detF, seconds), detF per tetrahedron, warning, metrics (this stage's
    part of metrics.json)."""
    __getattr__ = dict.__getitem__
    def __repr__(self):
        return "<sutura.Stage %r: %d nodes, %d tetrahedra, %s after %d iterations>" % (
            self["name"], len(self["rest"]), len(self["tetrahedra"]),
            "converged" if self["converged"] else "NOT CONVERGED", self["iterations"])

class Result(dict):
    """A run: stages (in order), metrics (metrics.json as a dict), converged, not_converged
    (reasons), messages, overrides, coarse_levels (grid sequencing, as run), output (the
    results folder, or None). r["gravity"] is
    the stage named gravity."""
    __getattr__ = dict.__getitem__
    def __getitem__(self, key):
        if isinstance(key, str) and not dict.__contains__(self, key):
            for s in dict.__getitem__(self, "stages"):
                if s["name"] == key:
                    return s
            raise KeyError("no stage or entry %r (stages: %s)" % (
                key, ", ".join(s["name"] for s in dict.__getitem__(self, "stages"))))
        return dict.__getitem__(self, key)
    def __repr__(self):
        return "<sutura.Result: %s, stages %s>" % (
            "converged" if self["converged"] else "NOT CONVERGED",
            ", ".join(s["name"] for s in self["stages"]))
)PY";

}  // namespace

PYBIND11_MODULE(sutura, m) {
  m.doc() =
      "sutura from Python: load a scene, override fields (the paths of --set), run it, and read "
      "every stage's rest and solved positions, tetrahedra, regions and metrics as numpy arrays "
      "and dicts. Bad input raises sutura.InputError (attributes file, line, component, field).";
  m.attr("__version__") = SUTURA_VERSION;

  py::object builtins = py::module_::import("builtins");
  py::dict ns;
  ns["__builtins__"] = builtins;
  ns["__name__"] = "sutura";
  py::exec(R"PY(
class InputError(ValueError):
    """A scene or input error (the program's exit code 1). Attributes: message, file, line,
    component, field (None when not known)."""
    message = file = line = component = field = None

class ConvergenceError(RuntimeError):
    """A solver did not converge where the run cannot go on."""
)PY",
           ns);
  py::exec(kPythonHelpers, ns);
  inputErrorType = ns["InputError"];
  convergenceErrorType = ns["ConvergenceError"];
  m.attr("InputError") = inputErrorType;
  m.attr("ConvergenceError") = convergenceErrorType;
  m.attr("Stage") = ns["Stage"];
  m.attr("Result") = ns["Result"];
  py::object stageType = ns["Stage"];
  py::object resultType = ns["Result"];

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raiseInputError(e);
    } catch (const ConvergenceError& e) {
      PyErr_SetString(convergenceErrorType.ptr(), e.what());
    }
  });

  auto wrap = [stageType, resultType](py::dict raw) {
    py::list stages;
    for (const py::handle s : raw["stages"].cast<py::list>()) stages.append(stageType(s));
    raw["stages"] = stages;
    return resultType(raw);
  };

  py::class_<PyScene>(m, "Scene",
                      "A scene loaded with its overrides, linked and initialised (meshes built), "
                      "as `sutura check` does; run() solves it once.")
      .def(py::init<const std::string&, const py::object&, bool>(), py::arg("file"),
           py::arg("overrides") = py::none(), py::arg("quiet") = true,
           "file: scene XML; overrides: {'node/Component.field': value} as --set (numbers at full "
           "precision, sequences joined by spaces); quiet: no messages or solver lines on stdout/stderr")
      .def(
          "run",
          [wrap](PyScene& s, const py::object& out, const py::object& coarse) {
            return wrap(s.run(out, coarse));
          },
          py::arg("out") = py::none(), py::arg("coarse") = "default",
          "Runs every stage; returns a sutura.Result. out: results folder to write (VTU, pictures, "
          "metrics.json, results.pvd, report.html; created, files replaced); None: a temporary "
          "folder, removed after reading. coarse: grid sequencing, as `sutura run --coarse`: "
          "{'breast.resolution': 13} or a list of such levels, coarsest first, or 'auto' (the scene's "
          "generated meshes at half their resolution); the stages are "
          "solved with those overrides first and each stage starts from its coarse solution. "
          "'default': as `sutura run` without --coarse ('auto' when a stage has at least 20000 "
          "tetrahedra and the meshes can say what is coarser); None or 'none': no coarse level")
      .def_property_readonly("stages", &PyScene::stageNames, "Stage names, in order")
      .def_property_readonly("messages", &PyScene::messages, "Messages so far (dicts)");

  m.def(
      "run",
      [wrap](const std::string& file, const py::object& overrides, const py::object& out, bool quiet,
             const py::object& coarse) {
        PyScene scene(file, overrides, quiet);
        return wrap(scene.run(out, coarse));
      },
      py::arg("file"), py::arg("overrides") = py::none(), py::arg("out") = py::none(),
      py::arg("quiet") = true, py::arg("coarse") = "default",
      "Loads, overrides, runs: sutura.Scene(file, overrides, quiet).run(out, coarse).");

  m.def(
      "components",
      []() {
        std::vector<std::string> names;
        for (const ComponentInfo* info : Factory::instance().all()) names.push_back(info->name);
        return names;
      },
      "Every registered component's name.");
}
