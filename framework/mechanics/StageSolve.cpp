#include "framework/mechanics/StageSolve.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>

#include "framework/mechanics/ConstraintComponent.h"
#include "framework/mechanics/Continuation.h"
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

// Smallest min det F a continuation step's guess must have to be solved from (else the step
// is halved), and the smallest step.
constexpr double kStepJacobian = 0.2;
constexpr double kSmallestStep = 1.0 / 256;

// The constraints of `node` at continuation parameter t (1: the stage's own), built.
std::unique_ptr<ConstraintSet> buildConstraints(Node& node, const TetMesh& rest, double t) {
  auto set = std::make_unique<ConstraintSet>(rest);
  for (ConstraintComponent* mapping : node.findComponent<ConstraintComponent>()) {
    const auto* continuable = dynamic_cast<const ContinuableConstraint*>(mapping);
    if (continuable && t < 1)
      continuable->addConditionsAt(*set, rest, t);
    else
      mapping->addConditions(*set, rest);
  }
  set->build();
  return set;
}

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

// Appends one step's report to the merged one (iterations and times continue).
void appendStep(SolveReport& merged, const SolveReport& r) {
  for (IterationRecord h : r.history) {
    h.iteration += merged.iterations;
    h.elapsedSeconds += merged.seconds;
    merged.history.push_back(h);
  }
  merged.iterations += r.iterations;
  merged.seconds += r.seconds;
  merged.assemblySeconds += r.assemblySeconds;
  merged.linearSolveSeconds += r.linearSolveSeconds;
  merged.factorizations += r.factorizations;
  merged.solver = r.solver;
  merged.energy = r.energy;
  merged.residualNorm = r.residualNorm;
  merged.converged = r.converged;
}

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

void solveStage(MechanicalState& state, RunContext& context) {
  const auto start = Clock::now();
  Node* node = state.node();
  const std::string stage =
      node ? (node->path() == "/" ? state.name() : node->path().substr(1)) : state.name();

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

  const std::unique_ptr<ConstraintSet> finalConstraints = buildConstraints(*node, rest, 1.0);
  const ConstraintSet& constraints = *finalConstraints;
  const AffineMap& map = constraints.map();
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
  Vector X = project(constraints, rest, guess);
  results.initialGuessResidual = (map.apply(X) - guess).lpNorm<Eigen::Infinity>();
  results.setupSeconds = secondsSince(start);

  SolveProgress progress(stage, std::cerr, context.stderrIsTerminal());
  const double startJacobian = system.minJacobian(X);
  const auto* continuation = dynamic_cast<const ContinuationSource*>(state.initialGuess.get());
  const int steps = continuation ? continuation->continuationSteps() : 1;
  const bool continued = continuation && (steps > 1 || (steps == 0 && !(startJacobian >= kStepJacobian)));
  if (continued) {
    // Continuation: from the rest shape (t = 0) to the stage's conditions (t = 1), each
    // step solved from the last. A fixed step count takes every step (unless a guess
    // inverts); automatic steps start at 1/2 and are halved while a guess is poor or a
    // solve fails, and doubled after a success.
    const std::string solverName =
        dynamic_cast<Component*>(solver) ? dynamic_cast<Component*>(solver)->className() : "solver";
    SolveReport merged;
    merged.solver = solverName;
    Vector x = rest.positions();
    double t = 0, dt = steps > 1 ? 1.0 / steps : 0.5;
    int taken = 0, halvings = 0;
    std::string failure, path;
    while (t < 1 && failure.empty()) {
      const double next = (steps > 1 && taken + 1 == steps) || t + dt > 1 - 1e-12 ? 1.0 : t + dt;
      std::unique_ptr<ConstraintSet> stepSet = next < 1 ? buildConstraints(*node, rest, next) : nullptr;
      const ConstraintSet& set = stepSet ? *stepSet : constraints;
      ReducedSystem stepSystem(termPointers, set.map());
      Vector Xs = project(set, rest, continuation->continuationGuess(rest, x, t, next));
      const double j = stepSystem.minJacobian(Xs);
      SolveReport r;
      if (j >= kStepJacobian || (steps > 1 && j > 0)) {
        std::unique_ptr<Minimizer> stepMinimizer = solver->makeMinimizer();
        const int offset = merged.iterations;
        const double elapsed = merged.seconds;
        r = stepMinimizer->minimize(stepSystem, Xs, [&](const IterationRecord& record) {
          IterationRecord shifted = record;
          shifted.iteration += offset;
          shifted.elapsedSeconds += elapsed;
          progress.iteration(shifted);
        });
        appendStep(merged, r);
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
    merged.message = merged.converged ? "closing by continuation in " + std::to_string(taken) +
                                            " steps (t = " + path + "; " + std::to_string(halvings) +
                                            " steps halved), last step: " + merged.message
                                      : failure;
    results.solve = merged;
  } else if (!(startJacobian > 0)) {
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
