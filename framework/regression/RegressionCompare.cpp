#include "framework/regression/RegressionCompare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

namespace sutura {
namespace {

std::string sci(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3e", v);
  return buffer;
}

// Size of the body: the scale of relative position differences.
double bodySize(const Vector& x) {
  if (x.size() < 3) return 0;
  const Eigen::Map<const Eigen::Matrix3Xd> p(x.data(), 3, x.size() / 3);
  return (p.rowwise().maxCoeff() - p.rowwise().minCoeff()).norm();
}

RegressionRow compareStage(const std::string& scene, const StageSnapshot* ref, const StageSnapshot* run,
                           const std::string& name, const RegressionTolerance& tol) {
  RegressionRow row{scene, name, 0, 0, RegressionStatus::Pass, {}};
  std::string iterationFailure;
  auto fail = [&](std::string why) {
    row.status = RegressionStatus::Fail;
    row.detail = std::move(why);
    return row;
  };
  if (!run) return fail("the run has no stage '" + name + "'");
  if (!ref)
    return fail("the reference has no stage '" + name + "' (run sutura regress --update " + scene + ")");
  if (!run->converged)
    return fail("did not converge: " +
                (run->message.empty() ? std::string("no reason given") : run->message));
  if (run->nodes != ref->nodes || run->positions.size() != ref->positions.size())
    return fail("the mesh changed: " + std::to_string(run->nodes) + " nodes, the reference has " +
                std::to_string(ref->nodes));
  if (!run->positions.allFinite()) return fail("a position is not finite");
  row.iterations = run->iterations;
  row.referenceIterations = ref->iterations;
  if (ref->iterations < 0)
    return fail("the reference has no iteration count (run sutura regress --update " + scene + ")");
  if (run->iterations < 0) return fail("the run reports no iteration count");
  if (run->iterations > tol.allowedIterations(ref->iterations)) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "%d solver iterations, the reference took %d (allowed: %s = %g)",
                  run->iterations, ref->iterations, formatIterationTolerance(tol).c_str(),
                  tol.allowedIterations(ref->iterations));
    // Positions are still compared below for the table's numbers; the row fails either way.
    iterationFailure = buffer;
  }

  const double size = bodySize(ref->positions);
  bool ok = true;
  std::string worst;
  double worstExcess = -1;
  for (Eigen::Index n = 0; n < ref->positions.size() / 3; ++n) {
    const double d = (run->positions.segment<3>(3 * n) - ref->positions.segment<3>(3 * n)).norm();
    row.maxAbsDiff = std::max(row.maxAbsDiff, d);
    if (size > 0) row.maxRelDiff = std::max(row.maxRelDiff, d / size);
    const double allowed = tol.absolute + tol.relative * size;
    if (d > allowed) ok = false;
    const double excess = allowed > 0 ? d / allowed : (d > 0 ? INFINITY : 0);
    if (excess > worstExcess && d > 0) {
      worstExcess = excess;
      worst = "node " + std::to_string(n) + " moved " + sci(d) + " m";
    }
  }
  for (const auto& [key, refValue] : ref->scalars) {
    auto it =
        std::find_if(run->scalars.begin(), run->scalars.end(), [&](const auto& p) { return p.first == key; });
    if (it == run->scalars.end()) {
      ok = false;
      worst = "result '" + key + "' is missing from the run";
      worstExcess = INFINITY;
      continue;
    }
    const double value = it->second;
    const double d = std::abs(value - refValue);
    const double rel = refValue != 0 ? d / std::abs(refValue) : (d > 0 ? INFINITY : 0);
    const bool same = (value == refValue) || (std::isnan(value) && std::isnan(refValue));
    if (!same) row.maxRelDiff = std::max(row.maxRelDiff, rel);
    const double allowed = tol.absolute + tol.relative * std::abs(refValue);
    if (!same && !(d <= allowed)) ok = false;
    const double excess = same ? 0 : (allowed > 0 ? d / allowed : INFINITY);
    if (excess > worstExcess && !same) {
      worstExcess = excess;
      worst = key + " " + sci(value) + " (reference " + sci(refValue) + ")";
    }
  }
  if (!iterationFailure.empty()) return fail(iterationFailure + (ok ? "" : "; " + worst));
  if (!ok) return fail(worst);
  row.detail = worst.empty() ? "identical" : "worst: " + worst;
  return row;
}

}  // namespace

const char* regressionStatusName(RegressionStatus status) {
  switch (status) {
    case RegressionStatus::Pass:
      return "ok";
    case RegressionStatus::Fail:
      return "FAIL";
    case RegressionStatus::Missing:
      return "MISSING";
    case RegressionStatus::Error:
      return "ERROR";
  }
  return "?";
}

std::vector<RegressionRow> compareSnapshots(const SceneSnapshot& reference, const SceneSnapshot& actual,
                                            const RegressionTolerance& tolerance,
                                            const std::vector<std::string>& stages) {
  std::vector<std::string> names = stages;
  if (names.empty()) {
    std::set<std::string> seen;
    for (const auto& s : reference.stages)
      if (seen.insert(s.name).second) names.push_back(s.name);
    for (const auto& s : actual.stages)
      if (seen.insert(s.name).second) names.push_back(s.name);
  }
  std::vector<RegressionRow> rows;
  const std::string& scene = actual.scene.empty() ? reference.scene : actual.scene;
  if (names.empty()) rows.push_back({scene, "-", 0, 0, RegressionStatus::Fail, "no stage to compare"});
  for (const auto& name : names)
    rows.push_back(compareStage(scene, reference.stage(name), actual.stage(name), name, tolerance));
  return rows;
}

std::string formatRegressionTable(const std::vector<RegressionRow>& rows) {
  std::size_t sceneWidth = 5, stageWidth = 5;
  for (const auto& r : rows) {
    sceneWidth = std::max(sceneWidth, r.scene.size());
    stageWidth = std::max(stageWidth, r.stage.size());
  }
  auto pad = [](std::string s, std::size_t w) {
    return s + std::string(w > s.size() ? w - s.size() : 0, ' ');
  };
  std::string out = pad("scene", sceneWidth) + "  " + pad("stage", stageWidth) +
                    "  max abs [m]  max rel      iterations  status   detail\n";
  for (const auto& r : rows) {
    const bool numbers = r.status == RegressionStatus::Pass ||
                         (r.status == RegressionStatus::Fail && r.maxAbsDiff + r.maxRelDiff > 0);
    out += pad(r.scene, sceneWidth) + "  " + pad(r.stage, stageWidth) + "  " +
           pad(numbers ? sci(r.maxAbsDiff) : "-", 11) + "  " + pad(numbers ? sci(r.maxRelDiff) : "-", 11) +
           "  " +
           pad(r.iterations >= 0
                   ? std::to_string(r.iterations) + " (ref " +
                         (r.referenceIterations >= 0 ? std::to_string(r.referenceIterations) : "?") + ")"
                   : "-",
               10) +
           "  " + pad(regressionStatusName(r.status), 7) + "  " + r.detail + "\n";
  }
  return out;
}

bool allPassed(const std::vector<RegressionRow>& rows) {
  return !rows.empty() && std::all_of(rows.begin(), rows.end(), [](const RegressionRow& r) {
    return r.status == RegressionStatus::Pass;
  });
}

}  // namespace sutura
