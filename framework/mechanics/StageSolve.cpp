#include "framework/mechanics/StageSolve.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>

#include "framework/core/Progress.h"
#include "framework/mechanics/ConstraintComponent.h"
#include "framework/mechanics/EnergyComponent.h"
#include "framework/mechanics/ReducedSystem.h"
#include "framework/mechanics/SolveProgress.h"
#include "framework/mechanics/SolverComponent.h"

namespace sutura {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The rest configuration: the mesh, with the points of another solved state if asked.
TetMesh restConfiguration(MechanicalState& state) {
  TetMesh rest = state.topology->mesh();
  if (!state.restFrom) return rest;
  const MechanicalState& source = *state.restFrom.get();
  if (!source.solved())
    state.fail(state.restFrom,
               "state " + source.path() + " has not been solved: it must come earlier in the scene");
  if (!source.converged()) state.warn("rest shape taken from " + source.path() + ", which did not converge");
  const Vector& x = source.positions();
  for (int n = 0; n < rest.nodeCount(); ++n) rest.points.col(n) = x.segment<3>(3 * n);
  for (int t = 0; t < rest.tetCount(); ++t)
    if (!(rest.tetVolume(t) > 0))
      state.fail(state.restFrom, "the solved shape of " + source.path() +
                                     " has an inverted or flat tetrahedron (" + std::to_string(t) +
                                     "): it cannot be a rest shape");
  return rest;
}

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

void solveStage(MechanicalState& state, RunContext& context) {
  const auto start = Clock::now();
  Node* node = state.node();
  const std::string stage =
      node ? (node->path() == "/" ? state.name() : node->path().substr(1)) : state.name();

  Progress::event(stage, "setting up: energy terms, constraint map");
  state.setRest(restConfiguration(state));
  const TetMesh& rest = state.mesh();

  std::vector<std::unique_ptr<EnergyTerm>> terms;
  std::vector<std::string> termComponents;
  for (EnergyComponent* field : node->findComponent<EnergyComponent>()) {
    terms.push_back(field->makeTerm(rest));
    auto* component = dynamic_cast<Component*>(field);
    termComponents.push_back(component ? component->path() : terms.back()->label());
  }
  if (terms.empty())
    state.fail("node '" + node->path() + "' has no force field: there is nothing to minimise");

  ConstraintSet constraints(rest);
  for (ConstraintComponent* mapping : node->findComponent<ConstraintComponent>())
    mapping->addConditions(constraints, rest);
  const AffineMap& map = constraints.build();
  for (const std::string& note : constraints.notes()) state.info(note);

  std::vector<const EnergyTerm*> termPointers;
  for (const auto& t : terms) termPointers.push_back(t.get());
  ReducedSystem system(termPointers, map);

  SolverComponent* solver = node->findOneComponent<SolverComponent>();
  std::unique_ptr<Minimizer> minimizer = solver->makeMinimizer();

  StageResults results;
  results.unknowns = map.reducedSize();
  results.constraintNotes = constraints.notes();

  const Vector guess = state.initialGuess ? state.initialGuess->initialPositions(rest) : rest.positions();
  if (guess.size() != 3 * rest.nodeCount())
    state.fail(state.initialGuess, "the initial guess has " + std::to_string(guess.size() / 3) +
                                       " nodes, the mesh " + std::to_string(rest.nodeCount()));
  // Project the guess from the nodes that own unknowns only: followers (knitted, stuck)
  // are then placed by their masters instead of dragging them towards themselves.
  std::vector<int> ownRows;
  for (int n = 0; n < rest.nodeCount(); ++n)
    if (constraints.unknownCount(n) > 0)
      for (int d = 0; d < 3; ++d) ownRows.push_back(3 * n + d);
  Vector X = map.reduce(guess, ownRows);
  results.initialGuessResidual = (map.apply(X) - guess).lpNorm<Eigen::Infinity>();
  results.setupSeconds = secondsSince(start);

  SolveProgress progress(stage);
  const double startJacobian = system.minJacobian(X);
  if (!(startJacobian > 0)) {
    results.solve.converged = false;
    results.solve.solver =
        dynamic_cast<Component*>(solver) ? dynamic_cast<Component*>(solver)->className() : "solver";
    results.solve.message =
        "the initial configuration, projected onto the constraints, inverts elements (min det F = " +
        std::to_string(startJacobian) + "); give an initialGuess that closes the geometry gradually";
  } else {
    results.solve = minimizer->minimize(system, X, [&](const IterationRecord& r) { progress.iteration(r); });
    if (results.solve.solver.empty())
      results.solve.solver =
          dynamic_cast<Component*>(solver) ? dynamic_cast<Component*>(solver)->className() : "solver";
  }
  progress.summary(results.solve, results.unknowns);

  Vector x = map.apply(X);
  results.constraints = constraints.residuals(x);
  const std::vector<double> energies = system.termEnergies(x);
  for (std::size_t i = 0; i < terms.size(); ++i) {
    results.energies.push_back({terms[i]->label(), termComponents[i], energies[i]});
    results.totalEnergy += energies[i];
  }
  results.tetJacobian = tetJacobians(rest, x);
  results.minJacobian = results.tetJacobian.empty()
                            ? std::numeric_limits<double>::infinity()
                            : *std::min_element(results.tetJacobian.begin(), results.tetJacobian.end());
  results.tetEnergyDensity = tetEnergyDensities(rest, system, x);

  char line[200];
  std::snprintf(line, sizeof line, "constraint residual %.3e m over %zu conditions",
                results.constraints.maxResidual, results.constraints.perCondition.size());
  state.info(line);
  if (!results.solve.converged) context.markNotConverged(state.path() + ": " + results.solve.message);
  state.setSolution(std::move(x), std::move(results));
}

}  // namespace sutura
