// The text format of regression references (formatReference, parseReference and the
// files), apart from taking a snapshot of a solved scene (SceneSnapshot.cpp), so that the
// reader stands alone (tools/fuzzers/ReferenceReaderFuzzer.cpp links only this file).
#include <unistd.h>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/base/InputFile.h"
#include "framework/base/PrintableText.h"
#include "framework/regression/RegressionList.h"
#include "framework/regression/SceneSnapshot.h"

namespace fs = std::filesystem;

namespace sutura {
namespace {

constexpr const char* kMagic = "sutura-reference 2";
constexpr const char* kMagicVersion1 = "sutura-reference 1";  // iterations as `info iterations`

std::string full(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

bool readDouble(const std::string& text, double& out) {
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, out);
  if (ec == std::errc() && p == end) return true;
  // from_chars refuses "inf"/"nan" spelled by printf differently on some libraries.
  if (text == "inf")
    out = INFINITY;
  else if (text == "-inf")
    out = -INFINITY;
  else if (text == "nan" || text == "-nan")
    out = NAN;
  else
    return false;
  return true;
}

}  // namespace

// Keys are single words in the file.
std::string referenceWord(std::string s) {
  for (char& c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  return s.empty() ? "_" : s;
}

std::string referenceLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string formatReference(const SceneSnapshot& s) {
  std::ostringstream out;
  out << "# sutura scene regression reference, written by `sutura regress --update " << s.scene << "`.\n"
      << "# Do not edit: a moved result is reviewed as a change of this file. Doubles are %.17g (exact).\n"
      << kMagic << "\n"
      << "scene " << referenceWord(s.scene) << "\n"
      << "file " << referenceWord(s.file) << "\n"
      << "version " << referenceWord(s.version) << "\n"
      << "tolerance abs=" << full(s.tolerance.absolute) << " rel=" << full(s.tolerance.relative)
      << " iterations=" << formatIterationTolerance(s.tolerance) << "\n";
  for (const auto& o : s.overrides) out << "set " << referenceLine(o) << "\n";
  for (const StageSnapshot& st : s.stages) {
    out << "\nstage " << referenceWord(st.name) << "\n"
        << "converged " << (st.converged ? 1 : 0) << "\n";
    if (!st.message.empty()) out << "message " << referenceLine(st.message) << "\n";
    out << "solver " << referenceLine(st.solver) << "\n"
        << "nodes " << st.nodes << "\n"
        << "tetrahedra " << st.tetrahedra << "\n";
    if (st.iterations >= 0) out << "iterations " << st.iterations << "\n";
    for (const auto& [k, v] : st.scalars) out << "scalar " << referenceWord(k) << " " << full(v) << "\n";
    for (const auto& [k, v] : st.info) out << "info " << referenceWord(k) << " " << full(v) << "\n";
    out << "positions " << st.positions.size() / 3 << "\n";
    for (Eigen::Index n = 0; n < st.positions.size() / 3; ++n)
      out << n << " " << full(st.positions[3 * n]) << " " << full(st.positions[3 * n + 1]) << " "
          << full(st.positions[3 * n + 2]) << "\n";
    out << "end\n";
  }
  return out.str();
}

namespace {

// Reads a reference text line by line: header lines, then stages (each closed by `end`).
class ReferenceReader {
 public:
  ReferenceReader(const std::string& text, const std::string& fileName)
      : text_(text), in_(text), fileName_(fileName) {}

  SceneSnapshot read() {
    std::string line;
    if (!next(line) || (line != kMagic && line != kMagicVersion1))
      throw error("not a sutura reference file (expected '" + std::string(kMagic) + "')");
    version1_ = line == kMagicVersion1;
    while (next(line)) {
      auto [key, value] = split(line);
      if (key == "stage") {
        if (!ended_) throw error("stage '" + stage_->name + "' has no 'end'");
        snapshot_.stages.emplace_back();
        stage_ = &snapshot_.stages.back();
        stage_->name = value;
        ended_ = false;
      } else if (!stage_) {
        headerLine(key, value);
      } else if (ended_) {
        throw error("'" + printableText(key) + "' after the end of stage '" + printableText(stage_->name) +
                    "'");
      } else {
        stageLine(key, value);
      }
    }
    if (!ended_) throw error("stage '" + stage_->name + "' has no 'end' (truncated file?)");
    return std::move(snapshot_);
  }

 private:
  InputError error(const std::string& m) const {
    return InputError(m, SourceLocation{fileName_, lineNumber_});
  }

  // The next line that is neither empty nor a comment.
  bool next(std::string& l) {
    while (std::getline(in_, l)) {
      ++lineNumber_;
      if (!l.empty() && l.back() == '\r') l.pop_back();
      if (l.empty() || l[0] == '#') continue;
      return true;
    }
    return false;
  }
  static std::pair<std::string, std::string> split(const std::string& l) {
    const auto sp = l.find(' ');
    return {l.substr(0, sp), sp == std::string::npos ? "" : l.substr(sp + 1)};
  }
  double number(const std::string& t) const {
    double v = 0;
    if (!readDouble(t, v)) throw error("'" + printableText(t) + "' is not a number");
    return v;
  }
  int integer(const std::string& t) const {
    int v = 0;
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size() || v < 0)
      throw error("'" + printableText(t) + "' is not a count");
    return v;
  }

  void headerLine(const std::string& key, const std::string& value) {
    if (key == "scene")
      snapshot_.scene = value;
    else if (key == "file")
      snapshot_.file = value;
    else if (key == "version")
      snapshot_.version = value;
    else if (key == "set")
      snapshot_.overrides.push_back(value);
    else if (key == "tolerance")
      toleranceLine(value);
    else
      throw error("unknown header line '" + printableText(key) + "'");
  }

  void toleranceLine(const std::string& value) {
    std::istringstream w(value);
    for (std::string t; w >> t;) {
      if (t.rfind("abs=", 0) == 0)
        snapshot_.tolerance.absolute = number(t.substr(4));
      else if (t.rfind("rel=", 0) == 0)
        snapshot_.tolerance.relative = number(t.substr(4));
      else if (t.rfind("iterations=", 0) != 0 || !parseIterationTolerance(t.substr(11), snapshot_.tolerance))
        throw error("bad tolerance '" + printableText(t) + "'");
    }
  }

  void stageLine(const std::string& key, const std::string& value) {
    StageSnapshot& stage = *stage_;
    if (key == "converged")
      stage.converged = value == "1";
    else if (key == "message")
      stage.message = value;
    else if (key == "solver")
      stage.solver = value;
    else if (key == "nodes")
      stage.nodes = integer(value);
    else if (key == "tetrahedra")
      stage.tetrahedra = integer(value);
    else if (key == "iterations")
      stage.iterations = integer(value);
    else if (key == "scalar" || key == "info") {
      auto [name, v] = split(value);
      if (v.empty()) throw error("expected '" + key + " NAME VALUE'");
      if (version1_ && key == "info" && name == "iterations")
        stage.iterations = integer(v);
      else
        (key == "scalar" ? stage.scalars : stage.info).emplace_back(name, number(v));
    } else if (key == "positions")
      positions(integer(value));
    else if (key == "end")
      ended_ = true;
    else
      throw error("unknown stage line '" + printableText(key) + "'");
  }

  void positions(int count) {
    // Each position is a line of at least 8 characters ("0 0 0 0\n"): a count the file
    // cannot hold is refused before anything is allocated for it.
    if (static_cast<std::size_t>(count) > text_.size() / 8)
      throw error("'positions " + std::to_string(count) + "' claims more positions than the file can hold");
    Vector& x = stage_->positions;
    x.resize(3 * static_cast<Eigen::Index>(count));
    std::string line;
    for (int n = 0; n < count; ++n) {
      if (!next(line)) throw error("the file ends inside the positions of stage '" + stage_->name + "'");
      std::istringstream w(line);
      std::string index, a, b, c, extra;
      if (!(w >> index >> a >> b >> c) || (w >> extra) || index != std::to_string(n))
        throw error("expected 'NODE x y z' for node " + std::to_string(n));
      x[3 * n] = number(a);
      x[3 * n + 1] = number(b);
      x[3 * n + 2] = number(c);
    }
  }

  const std::string& text_;
  std::istringstream in_;
  std::string fileName_;
  int lineNumber_ = 0;
  bool version1_ = false;
  SceneSnapshot snapshot_;
  StageSnapshot* stage_ = nullptr;
  bool ended_ = true;
};

}  // namespace

SceneSnapshot parseReference(const std::string& text, const std::string& fileName) {
  return ReferenceReader(text, fileName).read();
}

SceneSnapshot readReferenceFile(const std::string& path) {
  return parseReference(readInputFile(path, "reference file"), path);
}

void writeReferenceFile(const std::string& path, const SceneSnapshot& snapshot) {
  const fs::path target(path);
  if (!target.parent_path().empty()) fs::create_directories(target.parent_path());
  const fs::path temporary =
      target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary);
    out << formatReference(snapshot);
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(temporary, ec);
      throw InputError("cannot write " + temporary.string());
    }
  }
  fs::rename(temporary, target);
}

}  // namespace sutura
