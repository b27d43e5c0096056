#pragma once
// Running a scene for a regression test: load (with the entry's overrides), link, init,
// run into a temporary folder that is removed afterwards, and keep the snapshot.
#include <memory>

#include "framework/regression/RegressionList.h"
#include "framework/regression/SceneSnapshot.h"

namespace sutura {

class Scene;

// Runs a loaded (not yet linked) scene into a temporary output folder and snapshots the
// stages (empty: all). InputError for scene problems (they propagate); a solver that does
// not converge gives stages marked not converged, not an exception.
SceneSnapshot runAndSnapshot(Scene& scene, const std::vector<std::string>& stages = {});

// Loads entry.scenePath with entry.overrides and runs it; the snapshot carries the entry's
// name, file, tolerance and overrides.
SceneSnapshot runRegressionEntry(const RegressionEntry& entry);

}  // namespace sutura
