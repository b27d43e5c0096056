#pragma once
// The names of the files a run writes into its results folder. Scenes come from anywhere,
// so a file name from a scene is a plain name: no '/', no "..", not absolute, not hidden,
// not the names sutura keeps for itself (run.json, the results marker). Anything else is an
// input error, so that a scene can never write outside its results folder.
#include <string>
#include <string_view>

namespace sutura {

// The record of the run and the marker of a results folder (tools/cli/OutputFolder).
inline constexpr const char* kRunRecordFile = "run.json";
inline constexpr const char* kResultsMarkerFile = ".sutura-results";

// Why `name` is not a plain output file name, "" when it is one.
std::string outputNameProblem(std::string_view name);

}  // namespace sutura
