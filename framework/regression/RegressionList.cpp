#include "framework/regression/RegressionList.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "framework/base/Error.h"
#include "framework/base/PrintableText.h"

namespace fs = std::filesystem;

namespace sutura {
namespace {

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream in(line);
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

std::string stripComment(const std::string& line) {
  const auto hash = line.find('#');
  return hash == std::string::npos ? line : line.substr(0, hash);
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::string resolveDir(const std::string& baseDir, const std::string& dir) {
  fs::path p(dir);
  if (p.is_relative()) p = fs::path(baseDir.empty() ? "." : baseDir) / p;
  return fs::absolute(p).lexically_normal().string();
}

}  // namespace

std::string formatIterationTolerance(const RegressionTolerance& t) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17gx+%.17g", t.iterationFactor, t.iterationSlack);
  return buffer;
}

bool parseIterationTolerance(const std::string& text, RegressionTolerance& t) {
  const auto x = text.find("x+");
  if (x == std::string::npos) return false;
  double factor = 0, slack = 0;
  const char* a = text.data();
  const auto [endFactor, ecFactor] = std::from_chars(a, a + x, factor);
  const auto [endSlack, ecSlack] = std::from_chars(a + x + 2, a + text.size(), slack);
  if (ecFactor != std::errc() || endFactor != a + x || ecSlack != std::errc() || endSlack != a + text.size())
    return false;
  if (!(factor >= 1) || !(slack >= 0) || !std::isfinite(factor) || !std::isfinite(slack)) return false;
  t.iterationFactor = factor;
  t.iterationSlack = slack;
  return true;
}

const char* regressionSuiteName(RegressionSuite suite) {
  return suite == RegressionSuite::Quick ? "quick" : "full";
}

const RegressionEntry* RegressionList::find(const std::string& name) const {
  for (const auto& e : entries)
    if (e.name == name) return &e;
  return nullptr;
}

const RegressionExclusion* RegressionList::findExclusion(const std::string& name) const {
  for (const auto& e : exclusions)
    if (e.scene == name || fs::path(e.scene).stem().string() == name) return &e;
  return nullptr;
}

std::string RegressionList::referencePath(const RegressionEntry& entry) const {
  // Plain names only (checked when the list is read); checked again here, where it matters.
  if (entry.name.empty() || entry.name.find('/') != std::string::npos || entry.name.front() == '.')
    throw InputError("regression scene name '" + printableText(entry.name) + "' is not a plain file name");
  return (fs::path(referenceDir) / (entry.name + ".ref")).string();
}

RegressionList parseRegressionList(const std::string& text, const std::string& fileName,
                                   const std::string& baseDir) {
  RegressionList list;
  list.file = fileName;
  list.sceneDir = resolveDir(baseDir, ".");
  list.referenceDir = resolveDir(baseDir, "references");
  RegressionTolerance defaults;
  RegressionEntry* current = nullptr;
  std::set<std::string> names;
  std::istringstream in(text);
  std::string raw;
  int lineNumber = 0;
  auto error = [&](const std::string& message) -> InputError {
    return InputError(message, SourceLocation{fileName, lineNumber});
  };
  auto readTolerance = [&](const std::vector<std::string>& w, RegressionTolerance& t) {
    if (w.size() < 2) throw error("tolerance needs abs=VALUE, rel=VALUE and/or iterations=FACTORx+SLACK");
    for (std::size_t i = 1; i < w.size(); ++i) {
      const auto eq = w[i].find('=');
      const std::string key = w[i].substr(0, eq), value = eq == std::string::npos ? "" : w[i].substr(eq + 1);
      if (key == "iterations") {
        if (!parseIterationTolerance(value, t))
          throw error("'" + w[i] +
                      "': expected iterations=FACTORx+SLACK, e.g. iterations=1.5x+2 (FACTOR >= 1)");
        continue;
      }
      double v = 0;
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (eq == std::string::npos || ec != std::errc() || end != value.data() + value.size() || !(v >= 0) ||
          !std::isfinite(v))
        throw error("'" + w[i] + "': expected abs=VALUE or rel=VALUE with a number >= 0");
      if (key == "abs")
        t.absolute = v;
      else if (key == "rel")
        t.relative = v;
      else
        throw error("'" + key + "': a tolerance is abs=..., rel=... or iterations=...");
    }
  };
  while (std::getline(in, raw)) {
    ++lineNumber;
    const std::string line = trim(stripComment(raw));
    if (line.empty()) continue;
    const std::vector<std::string> w = words(line);
    const std::string& key = w[0];
    if (key == "scene") {
      if (w.size() != 2) throw error("expected 'scene NAME'");
      // The name is a file name twice over (NAME.xml in the scenes folder, NAME.ref in the
      // references folder): a plain name only, so that --update never writes elsewhere.
      if (w[1] == "." || w[1] == ".." || w[1].find_first_of("/\\") != std::string::npos ||
          w[1].front() == '.')
        throw error("scene name '" + printableText(w[1]) +
                    "' must be a plain file name (no '/', no leading '.'): its reference is NAME.ref in the "
                    "references folder");
      if (!names.insert(w[1]).second) throw error("scene '" + w[1] + "' is listed twice");
      RegressionEntry e;
      e.name = w[1];
      e.file = w[1] + ".xml";
      e.tolerance = defaults;
      e.line = lineNumber;
      list.entries.push_back(std::move(e));
      current = &list.entries.back();
    } else if (key == "exclude") {
      const std::string rest = trim(line.substr(7));
      const auto space = rest.find_first_of(" \t");
      if (space == std::string::npos)
        throw error("expected 'exclude SCENE REASON...': the reason is mandatory");
      RegressionExclusion x{rest.substr(0, space), trim(rest.substr(space)), lineNumber};
      if (!names.insert(x.scene).second) throw error("scene '" + x.scene + "' is listed twice");
      list.exclusions.push_back(std::move(x));
      current = nullptr;
    } else if (key == "scenes" || key == "references") {
      if (current || !list.entries.empty() || !list.exclusions.empty())
        throw error("'" + key + "' must come before the first scene");
      if (w.size() != 2) throw error("expected '" + key + " FOLDER'");
      (key == "scenes" ? list.sceneDir : list.referenceDir) = resolveDir(baseDir, w[1]);
    } else if (key == "tolerance") {
      readTolerance(w, current ? current->tolerance : defaults);
    } else if (!current) {
      throw error("'" + key +
                  "' outside a scene block (known: scenes, references, tolerance, scene, exclude)");
    } else if (key == "file") {
      if (w.size() != 2) throw error("expected 'file SCENE.xml'");
      current->file = w[1];
    } else if (key == "suite") {
      if (w.size() != 2 || (w[1] != "quick" && w[1] != "full"))
        throw error("expected 'suite quick' or 'suite full'");
      current->suite = w[1] == "quick" ? RegressionSuite::Quick : RegressionSuite::Full;
    } else if (key == "stages") {
      if (w.size() < 2) throw error("expected 'stages all' or 'stages NAME...'");
      current->stages.clear();
      if (!(w.size() == 2 && w[1] == "all")) current->stages.assign(w.begin() + 1, w.end());
    } else if (key == "set") {
      const std::string value = trim(line.substr(3));
      if (value.find('=') == std::string::npos || value.find('.') == std::string::npos)
        throw error("expected 'set path/Component.field=value'");
      current->overrides.push_back(value);
    } else {
      throw error("unknown keyword '" + key +
                  "' (known: scene, file, suite, stages, tolerance, set, exclude)");
    }
  }
  for (auto& e : list.entries) {
    fs::path p(e.file);
    if (p.is_relative()) p = fs::path(list.sceneDir) / p;
    e.scenePath = p.lexically_normal().string();
  }
  return list;
}

RegressionList readRegressionList(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read the regression list " + path);
  std::stringstream text;
  text << in.rdbuf();
  return parseRegressionList(text.str(), path, fs::path(path).parent_path().string());
}

std::vector<std::string> unlistedScenes(const RegressionList& list) {
  std::vector<std::string> missing;
  std::error_code ec;
  if (!fs::is_directory(list.sceneDir, ec)) return missing;
  std::set<std::string> covered;
  for (const auto& e : list.entries) covered.insert(fs::path(e.scenePath).lexically_normal().string());
  for (const auto& entry : fs::directory_iterator(list.sceneDir)) {
    if (entry.path().extension() != ".xml") continue;
    const std::string path = entry.path().lexically_normal().string();
    if (covered.count(path)) continue;
    if (list.findExclusion(entry.path().filename().string()) ||
        list.findExclusion(entry.path().stem().string()))
      continue;
    missing.push_back(entry.path().filename().string());
  }
  std::sort(missing.begin(), missing.end());
  return missing;
}

}  // namespace sutura
