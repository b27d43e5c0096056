#pragma once
// Small helpers the study reports share: number formatting, markdown tables, the command
// line that produced a report, and writing a file.
#include <string>
#include <vector>

namespace sutura::study {

std::string fmt(const char* pattern, double value);
std::string percent(double value, double reference);  // (value - reference) / |reference| in %, "n/a" for 0
// A markdown table: header row, separator, rows.
std::string markdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows);
// "sutura-study convergence scenes/a.xml ..." as typed (arguments quoted when needed).
std::string commandLine(int argc, char** argv);
void writeFile(const std::string& path, const std::string& text);
// The end of a report: its computed verdicts, a notice when some run did not converge, the
// file written and said on stderr; the study's exit code (1 when a run did not converge).
int finishReport(std::string md, const std::string& verdicts, bool allConverged, const std::string& out);

}  // namespace sutura::study
