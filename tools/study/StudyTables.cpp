#include "tools/study/StudyTables.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sutura::study {

std::string fmt(const char* pattern, double value) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string percent(double value, double reference) {
  if (!(std::abs(reference) > 0) || !std::isfinite(value)) return "n/a";
  return fmt("%+.2f %%", 100 * (value - reference) / std::abs(reference));
}

std::string markdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows) {
  std::string out = "|";
  for (const auto& h : header) out += " " + h + " |";
  out += "\n|";
  for (size_t i = 0; i < header.size(); ++i) out += i == 0 ? ":---|" : "---:|";
  out += "\n";
  for (const auto& row : rows) {
    out += "|";
    for (const auto& c : row) out += " " + c + " |";
    out += "\n";
  }
  return out;
}

std::string commandLine(int argc, char** argv) {
  std::string out = "sutura-study";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.find_first_of(" \"'$") != std::string::npos) a = "'" + a + "'";
    out += " " + a;
  }
  return out;
}

void writeFile(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

int finishReport(std::string md, const std::string& verdicts, bool allConverged, const std::string& out) {
  md += "## Verdict (computed)\n\n" + verdicts + "\n";
  if (!allConverged)
    md += "Some runs did **not** converge (marked **NO** above): their numbers are the last iterate.\n\n";
  writeFile(out, md);
  std::fprintf(stderr, "sutura-study: wrote %s\n", out.c_str());
  return allConverged ? 0 : 1;
}

}  // namespace sutura::study
