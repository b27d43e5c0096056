#include "tools/study/StudyOptions.h"

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "framework/base/Error.h"
#include "tools/study/StudyRun.h"

namespace sutura::study {

std::string sourcePath(const std::string& relative) {
  return std::string(SUTURA_SOURCE_DIR) + "/" + relative;
}

std::string defaultReport(const std::string& study) { return "out/studies/" + study + ".md"; }

namespace {
double positiveNumber(const std::string& option, const std::string& v) {
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !(x > 0)) throw std::invalid_argument(option + ": '" + v + "' is not a number > 0");
  return x;
}
}  // namespace

StudyOptions parseStudyOptions(const std::vector<std::string>& args) {
  StudyOptions o;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--solver") {
      o.solverElement = solverElementFor(value());
    } else if (a == "--set") {
      o.overrides.push_back(value());
    } else if (a == "--coarse") {
      o.coarse.push_back(value());
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--resolutions") {
      std::stringstream s(value());
      std::string item;
      while (std::getline(s, item, ',')) {
        try {
          o.resolutions.push_back(std::stoi(item));
        } catch (const std::exception&) {
          throw std::invalid_argument("--resolutions: '" + item + "' is not a whole number");
        }
      }
      if (o.resolutions.size() < 2) throw std::invalid_argument("--resolutions needs at least two values");
    } else if (a == "--layers-per-resolution") {
      o.layersPerResolution = positiveNumber(a, value());
    } else if (a == "--rim-grading") {
      o.rimGrading = positiveNumber(a, value());
      if (o.rimGrading < 1) throw std::invalid_argument("--rim-grading: must be at least 1 (1 = uniform)");
    } else if (a == "--gmsh-grade") {
      o.gmshGrade = positiveNumber(a, value());
      if (o.gmshGrade < 1) throw std::invalid_argument("--gmsh-grade: must be at least 1 (1 = uniform)");
    } else if (a == "--sizes") {
      std::stringstream s(value());
      std::string item;
      while (std::getline(s, item, ',')) {
        try {
          size_t used = 0;
          const double h = std::stod(item, &used);
          if (used != item.size() || !(h > 0)) throw std::invalid_argument(item);
          o.sizes.push_back(h);
        } catch (const std::exception&) {
          throw std::invalid_argument("--sizes: '" + item + "' is not a size > 0 in mm");
        }
      }
      if (o.sizes.size() < 2) throw std::invalid_argument("--sizes needs at least two values");
    } else if (!a.empty() && a[0] == '-') {
      throw std::invalid_argument("unknown option " + a);
    } else {
      o.scenes.push_back(a);
    }
  }
  // A scene that is not there fails now, before any run and without a report.
  for (const std::string& scene : o.scenes)
    if (!o.help && !std::filesystem::is_regular_file(scene))
      throw InputError("scene not found: " + scene + " (scene paths are relative to the working directory)");
  return o;
}

}  // namespace sutura::study
