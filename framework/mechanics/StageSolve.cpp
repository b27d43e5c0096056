#include "framework/mechanics/StageSolve.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "framework/mechanics/Continuation.h"
#include "framework/mechanics/ReducedSystem.h"
#include "framework/mechanics/mesh/NodeTets.h"

#include <sys/resource.h>

namespace sutura {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// det F of each tetrahedron: deformed volume over rest volume.
std::vector<double> tetJacobians(const TetMesh& rest, const Vector& x) {
  std::vector<double> j(rest.tetCount());
  for (int t = 0; t < rest.tetCount(); ++t) {
    const auto& v = rest.tets[t];
    Mat3 Ds;
    for (int k = 0; k < 3; ++k) Ds.col(k) = x.segment<3>(3 * v[k + 1]) - x.segment<3>(3 * v[0]);
    j[t] = Ds.determinant() / 6.0 / rest.tetVolume(t);
  }
  return j;
}

// Energy per unit rest volume of each tetrahedron, from the terms whose elements are tetrahedra.
std::vector<double> tetEnergyDensities(const TetMesh& rest, const ReducedSystem& system, const Vector& x) {
  std::vector<double> density(rest.tetCount(), 0.0);
  const mesh::NodeTets tetsAt(rest);
  for (int i = 0; i < static_cast<int>(system.terms().size()); ++i) {
    const EnergyTerm& term = *system.terms()[i];
    if (term.nodesPerElement() != 4) continue;
    const std::vector<double> e = system.elementEnergies(i, x);
    for (int k = 0; k < term.elementCount(); ++k) {
      std::array<int, 4> nodes;
      std::copy(term.elementNodes(k), term.elementNodes(k) + 4, nodes.begin());
      const int t = tetsAt.tetWithNodes(nodes);
      if (t >= 0) density[t] += e[k] / rest.tetVolume(t);
    }
  }
  return density;
}

// Smallest min det F a continuation step's guess must have to be solved from (else the step
// is halved), and the smallest step.
constexpr double kStepJacobian = 0.2;
constexpr double kSmallestStep = 1.0 / 256;

// The unknowns that reproduce `positions` best, from the nodes that own unknowns only:
// followers (knitted, stuck) are then placed by their masters instead of dragging them
// towards themselves.
Vector project(const ConstraintSet& set, const TetMesh& rest, const Vector& positions) {
  std::vector<int> ownRows;
  for (int n = 0; n < rest.nodeCount(); ++n)
    if (set.unknownCount(n) > 0)
      for (int d = 0; d < 3; ++d) ownRows.push_back(3 * n + d);
  return set.map().reduce(positions, ownRows);
}

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// Continuation: from the rest shape (t = 0) to the stage's conditions (t = 1), each step
// solved from the last. A fixed step count takes every step (unless a guess inverts);
// automatic steps start at 1/2 and are halved while a guess is poor or a solve fails, and
// doubled after a success. X ends at the last converged step (projected on the stage's
// constraints when the continuation stops early).
SolveReport solveByContinuation(const StageProblem& problem, const StageReporting& report, int steps,
                                Vector& X) {
  const TetMesh& rest = *problem.rest;
  ConstraintSet& constraints = *problem.constraints;
  const ContinuationSource* continuation = problem.continuation;
  assert(problem.constraintsAt && problem.makeMinimizer);
  SolveReport merged;
  merged.solver = problem.solverName;
  Vector x = rest.positions();
  double t = 0, dt = steps > 1 ? 1.0 / steps : 0.5;
  int taken = 0, halvings = 0;
  std::string failure, path;
  while (t < 1 && failure.empty()) {
    const double next = (steps > 1 && taken + 1 == steps) || t + dt > 1 - 1e-12 ? 1.0 : t + dt;
    std::unique_ptr<ConstraintSet> stepSet = next < 1 ? problem.constraintsAt(next) : nullptr;
    if (stepSet) stepSet->build();
    const ConstraintSet& set = stepSet ? *stepSet : constraints;
    ReducedSystem stepSystem(problem.terms, set.map());
    Vector Xs = project(set, rest, continuation->continuationGuess(rest, x, t, next));
    const double j = stepSystem.minJacobian(Xs);
    SolveReport r;
    if (j >= kStepJacobian || (steps > 1 && j > 0)) {
      std::unique_ptr<Minimizer> stepMinimizer = problem.makeMinimizer();
      const int offset = merged.iterations;
      const double elapsed = merged.seconds;
      r = stepMinimizer->minimize(stepSystem, Xs, [&](const IterationRecord& record) {
        IterationRecord shifted = record;
        shifted.iteration += offset;
        shifted.elapsedSeconds += elapsed;
        if (report.iteration) report.iteration(shifted);
      });
      merged.append(r);
      merged.message = r.message;
    }
    if (r.converged) {
      x = set.map().apply(Xs);
      path += (path.empty() ? "" : ", ") + fixed(next, 3);
      t = next;
      ++taken;
      if (t >= 1) X = Xs;
      if (steps <= 1) dt = std::min(2 * dt, 0.5);
      continue;
    }
    const std::string why = j >= kStepJacobian || (steps > 1 && j > 0)
                                ? "the solve did not converge (" + r.message + ")"
                                : "its guess has min det F " + fixed(j, 3);
    if (steps > 1 || dt / 2 < kSmallestStep) {
      failure = "closing by continuation stopped at t = " + fixed(next, 4) + " (after t = " + fixed(t, 4) +
                "): " + why;
      X = project(constraints, rest, x);
    } else {
      dt /= 2;
      ++halvings;
    }
  }
  merged.converged = failure.empty();
  merged.message = merged.converged
                       ? "closing by continuation in " + std::to_string(taken) + " steps (t = " + path +
                             "; " + std::to_string(halvings) + " steps halved), last step: " + merged.message
                       : failure;
  return merged;
}

// What the stage reports of its solution x: constraint residuals, energies per term, det F
// and energy density per tetrahedron.
void measureSolution(const StageProblem& problem, const ReducedSystem& system,
                     const ConstraintSet& constraints, const Vector& x, StageResults& results) {
  const TetMesh& rest = *problem.rest;
  results.constraints = constraints.residuals(x);
  const std::vector<double> energies = system.termEnergies(x);
  for (std::size_t i = 0; i < problem.terms.size(); ++i) {
    results.energies.push_back({problem.terms[i]->label(), problem.termComponents[i], energies[i]});
    results.totalEnergy += energies[i];
  }
  results.tetJacobian = tetJacobians(rest, x);
  results.minJacobian = results.tetJacobian.empty()
                            ? std::numeric_limits<double>::infinity()
                            : *std::min_element(results.tetJacobian.begin(), results.tetJacobian.end());
  results.tetEnergyDensity = tetEnergyDensities(rest, system, x);
}

}  // namespace

double peakResidentMiB() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return double(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

StageSolution solveStage(const StageProblem& problem, const StageReporting& report) {
  assert(problem.rest && problem.constraints && problem.minimizer && !problem.terms.empty());
  const TetMesh& rest = *problem.rest;
  ConstraintSet& constraints = *problem.constraints;
  assert(problem.guess.size() == 3 * rest.nodeCount());

  const AffineMap& map = constraints.build();
  if (report.info)
    for (const std::string& note : constraints.notes()) report.info(note);

  ReducedSystem system(problem.terms, map);

  StageResults results;
  results.unknowns = map.reducedSize();
  results.constraintNotes = constraints.notes();
  results.startedFrom = problem.startedFrom;

  Vector X = project(constraints, rest, problem.guess);
  results.initialGuessResidual = (map.apply(X) - problem.guess).lpNorm<Eigen::Infinity>();
  double startJacobian = system.minJacobian(X);
  // A start that inverts elements gives way to the stage's own guess, when there is one.
  StageProblem fallback;
  const StageProblem* used = &problem;
  if (!(startJacobian > 0) && problem.fallbackGuess) {
    fallback = problem;
    fallback.guess = problem.fallbackGuess();
    fallback.continuation = problem.fallbackContinuation;
    fallback.fallbackGuess = nullptr;
    if (fallback.guess.size() == problem.guess.size()) {
      if (report.info)
        report.info("starting from " + problem.fallbackNote + " would invert elements (min det F " +
                    std::to_string(startJacobian) +
                    " after projection onto the constraints): starting from the "
                    "stage's own initial guess instead");
      used = &fallback;
      results.startedFrom.clear();  // its own guess after all
      X = project(constraints, rest, fallback.guess);
      results.initialGuessResidual = (map.apply(X) - fallback.guess).lpNorm<Eigen::Infinity>();
      startJacobian = system.minJacobian(X);
    }
  }
  results.setupSeconds = secondsSince(problem.setupStart);

  const ContinuationSource* continuation = used->continuation;
  const int steps = continuation ? continuation->continuationSteps() : 1;
  const bool continued = continuation && (steps > 1 || (steps == 0 && !(startJacobian >= kStepJacobian)));
  if (continued) {
    results.solve = solveByContinuation(*used, report, steps, X);
  } else if (!(startJacobian > 0)) {
    results.solve.converged = false;
    results.solve.solver = problem.solverName;
    results.solve.message =
        "the initial configuration, projected onto the constraints, inverts elements (min det F = " +
        std::to_string(startJacobian) + "); give an initialGuess that closes the geometry gradually";
  } else {
    const IterationObserver observe = report.iteration ? report.iteration : [](const IterationRecord&) {};
    results.solve = problem.minimizer->minimize(system, X, observe);
    if (results.solve.solver.empty()) results.solve.solver = problem.solverName;
  }

  results.peakResidentMiB = peakResidentMiB();
  Vector x = map.apply(X);
  measureSolution(problem, system, constraints, x, results);
  return {std::move(x), std::move(results)};
}

}  // namespace sutura
