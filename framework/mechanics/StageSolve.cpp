#include "framework/mechanics/StageSolve.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "framework/mechanics/ReducedSystem.h"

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
  std::map<std::array<int, 4>, int> tetOf;
  for (int t = 0; t < rest.tetCount(); ++t) {
    auto key = rest.tets[t];
    std::sort(key.begin(), key.end());
    tetOf.emplace(key, t);
  }
  for (int i = 0; i < static_cast<int>(system.terms().size()); ++i) {
    const EnergyTerm& term = *system.terms()[i];
    if (term.nodesPerElement() != 4) continue;
    const std::vector<double> e = system.elementEnergies(i, x);
    for (int k = 0; k < term.elementCount(); ++k) {
      std::array<int, 4> key;
      std::copy(term.elementNodes(k), term.elementNodes(k) + 4, key.begin());
      std::sort(key.begin(), key.end());
      auto found = tetOf.find(key);
      if (found != tetOf.end()) density[found->second] += e[k] / rest.tetVolume(found->second);
    }
  }
  return density;
}

}  // namespace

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

  // Project the guess from the nodes that own unknowns only: followers (knitted, stuck)
  // are then placed by their masters instead of dragging them towards themselves.
  std::vector<int> ownRows;
  for (int n = 0; n < rest.nodeCount(); ++n)
    if (constraints.unknownCount(n) > 0)
      for (int d = 0; d < 3; ++d) ownRows.push_back(3 * n + d);
  Vector X = map.reduce(problem.guess, ownRows);
  results.initialGuessResidual = (map.apply(X) - problem.guess).lpNorm<Eigen::Infinity>();
  results.setupSeconds = secondsSince(problem.setupStart);

  const double startJacobian = system.minJacobian(X);
  if (!(startJacobian > 0)) {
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

  Vector x = map.apply(X);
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
  return {std::move(x), std::move(results)};
}

}  // namespace sutura
