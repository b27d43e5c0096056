#pragma once
// What every results folder gets once the scene has run, from the files the exporters
// recorded (RunContext::outputs): results.pvd and results_skin.pvd (ParaView collections,
// ResultsCollection.h) and report.html (one page to look at, HtmlReport.h).
#include <string>
#include <vector>

#include "framework/core/RunContext.h"
#include "framework/core/Scene.h"

namespace sutura {

// `overrides` are the --set texts, shown in the report.
void writeRunIndex(const Scene& scene, RunContext& context, const std::vector<std::string>& overrides = {});

}  // namespace sutura
