#pragma once
// report.html: one self-contained page per results folder, readable from the file system in
// any browser (no scripts, no server, nothing fetched): the run's status and overrides, its
// warnings, and per stage the pictures the exporters drew (inline SVG), the convergence
// history (energy and residual against iteration, inline SVG plots) and the stage's
// metrics as tables (metrics.json), then the files of the folder.
#include <string>
#include <vector>

#include "framework/core/RunContext.h"
#include "framework/core/Scene.h"
#include "framework/mechanics/Minimizer.h"

namespace sutura {

inline constexpr const char* kHtmlReport = "report.html";

void writeHtmlReport(const Scene& scene, RunContext& context, const std::vector<std::string>& overrides);

// The history plot alone (exposed for tests): an SVG of `width` x `height` px with two panels,
// energy (J, linear) and residual (N, log scale) against the iteration number.
std::string convergencePlotSvg(const std::vector<IterationRecord>& history, int width = 760,
                               int height = 240);

}  // namespace sutura
