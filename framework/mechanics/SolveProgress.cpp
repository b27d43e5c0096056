#include "framework/mechanics/SolveProgress.h"

#include <cmath>
#include <cstdio>

#include "framework/base/Progress.h"

namespace sutura {

SolveProgress::SolveProgress(std::string stage)
    : stage_(std::move(stage)), start_(std::chrono::steady_clock::now()) {}

std::string SolveProgress::bar(double residual) const {
  // Progress measured in decades of residual reduction, ten decades for a full bar.
  if (firstResidual_ <= 0 || residual <= 0) return {};
  const double decades = std::log10(firstResidual_ / residual);
  const int width = 20;
  const int filled = std::max(0, std::min(width, static_cast<int>(std::lround(decades / 10.0 * width))));
  return "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] ";
}

void SolveProgress::iteration(const IterationRecord& r) {
  if (firstResidual_ < 0) firstResidual_ = r.residualNorm;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char line[256];
  std::snprintf(line, sizeof line,
                "%4d  E %+.9e J  |g| %.3e N  |dX| %.3e m  min detF(all terms) %.4f  %7.2f s", r.iteration,
                r.energy, r.residualNorm, r.stepNorm, r.minJacobian,
                r.elapsedSeconds > 0 ? r.elapsedSeconds : seconds);
  const bool redraw = Progress::mode() == Progress::Mode::Redraw;
  Progress::event(stage_, (redraw ? bar(r.residualNorm) : std::string()) + line);
}

void SolveProgress::summary(const SolveReport& report, int unknowns) {
  if (!report.converged && report.iterations == 0 && report.history.empty()) {
    // Refused before the first iteration: there is no energy or residual to show.
    Progress::line(stage_, (report.solver.empty() ? "solver" : report.solver) + ": NOT STARTED, " +
                               std::to_string(unknowns) + " unknowns: " + report.message);
    return;
  }
  char line[320];
  std::snprintf(
      line, sizeof line,
      "%s: %s after %d iterations, |g| %.3e N, E %.9e J, %d unknowns, %.3f s (assembly %.3f s, linear solves %.3f s)",
      report.solver.empty() ? "solver" : report.solver.c_str(),
      report.converged ? "converged" : "NOT CONVERGED", report.iterations, report.residualNorm, report.energy,
      unknowns, report.seconds, report.assemblySeconds, report.linearSolveSeconds);
  std::string text = line;
  if (!report.linearSolver.empty()) {
    std::snprintf(line, sizeof line, "; linear solver %s: %ld setups (%.3f s), %ld CG iterations, %.1f MiB",
                  report.linearSolver.c_str(), report.factorizations, report.linearSetupSeconds,
                  report.krylovIterations, double(report.linearSolverNonzeros) * 12.0 / (1024.0 * 1024.0));
    text += line;
  }
  if (report.localSweeps > 0) {
    std::snprintf(line, sizeof line, "; %ld local relaxation sweeps (%.3f s)", report.localSweeps,
                  report.localSeconds);
    text += line;
  }
  if (!report.converged && !report.message.empty()) text += ": " + report.message;
  Progress::line(stage_, text);
}

}  // namespace sutura
