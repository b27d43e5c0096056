#include "framework/stage/MechanicalState.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>

#include "framework/base/Progress.h"
#include "framework/core/Messages.h"
#include "framework/core/Node.h"
#include "framework/core/Scene.h"
#include "framework/mechanics/ConstraintComponent.h"
#include "framework/mechanics/EnergyComponent.h"
#include "framework/mechanics/SolveProgress.h"
#include "framework/mechanics/SolverComponent.h"
#include "framework/mechanics/StageSolve.h"
#include "framework/mechanics/mesh/DisplacementTransfer.h"
#include "framework/stage/StageNaming.h"
#include "framework/stage/StageOrder.h"

namespace sutura {
namespace {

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

}  // namespace

void MechanicalState::init() {
  if (!node()) return;
  if (!node()->findOneComponent<SolverComponent>())
    fail("node '" + node()->path() + "' has a MechanicalState but no solver: add one, e.g. <KinsolSolver/>");
  if (restFrom && restFrom.get() == this) fail(restFrom, "a state cannot be its own rest shape");
  // Components run in document order: a rest shape from a later state would not be solved
  // yet when this one runs, which is known now rather than after the earlier stages' solves.
  requireEarlierState(*this, restFrom, "when this stage starts: it must come earlier");
  if (restFrom && restFrom->topology.get() &&
      restFrom->topology->mesh().nodeCount() != topology->mesh().nodeCount())
    fail(restFrom, "state " + restFrom->path() + " has " +
                       std::to_string(restFrom->topology->mesh().nodeCount()) +
                       " nodes but this state's mesh has " + std::to_string(topology->mesh().nodeCount()));
}

// Gathers the stage from this state's node (its force fields, constraint mappings and
// solver), solves it (framework/mechanics/StageSolve.h) and keeps the result.
void MechanicalState::run(RunContext& context) {
  StageProblem problem;
  problem.setupStart = std::chrono::steady_clock::now();
  Node* node = this->node();
  const std::string stage = !progressLabel_.empty() ? progressLabel_ : node ? stageName(*this) : name();

  Progress::event(stage, "setting up: energy terms, constraint map");
  setRest(restConfiguration(*this));
  const TetMesh& rest = mesh();
  problem.rest = &rest;

  std::vector<std::unique_ptr<EnergyTerm>> terms;
  for (EnergyComponent* field : node->findComponent<EnergyComponent>()) {
    terms.push_back(field->makeTerm(rest));
    auto* component = dynamic_cast<Component*>(field);
    problem.terms.push_back(terms.back().get());
    problem.termComponents.push_back(component ? component->path() : terms.back()->label());
  }
  if (terms.empty()) fail("node '" + node->path() + "' has no force field: there is nothing to minimise");

  const std::vector<ConstraintComponent*> mappings = node->findComponent<ConstraintComponent>();
  ConstraintSet constraints(rest);
  for (ConstraintComponent* mapping : mappings) mapping->addConditions(constraints, rest);
  problem.constraints = &constraints;

  SolverComponent* solver = node->findOneComponent<SolverComponent>();
  std::unique_ptr<Minimizer> minimizer = solver->makeMinimizer();
  problem.minimizer = minimizer.get();
  auto* solverComponent = dynamic_cast<Component*>(solver);
  problem.solverName = solverComponent ? solverComponent->className() : "solver";

  // A guess that closes by continuation (Continuation.h) also says how the conditions
  // change along it.
  problem.continuation = dynamic_cast<const ContinuationSource*>(initialGuess.get());
  problem.constraintsAt = [&](double t) {
    auto set = std::make_unique<ConstraintSet>(rest);
    for (ConstraintComponent* mapping : mappings) {
      const auto* continuable = dynamic_cast<const ContinuableConstraint*>(mapping);
      if (continuable)
        continuable->addConditionsAt(*set, rest, t);
      else
        mapping->addConditions(*set, rest);
    }
    return set;
  };
  problem.makeMinimizer = [solver] { return solver->makeMinimizer(); };
  auto ownGuess = [this, &rest] {
    return initialGuess ? initialGuess->initialPositions(rest) : rest.positions();
  };
  mesh::TransferReport transfer;
  if (coarse_) {
    problem.guess = mesh::transferDisplacement(coarse_->rest, coarse_->positions, rest, transfer);
    if (std::string why = mesh::transferProblem(transfer, rest, coarse_->source, mesh::kDefaultMaxOutside);
        !why.empty()) {
      if (!coarse_->optional) fail("cannot start from the coarse level: " + why);
      warn("cannot start from the coarse level (" + why + "): starting from the stage's own guess");
      coarse_.reset();
    }
  }
  if (coarse_) {
    // Grid sequencing: the coarse solution replaces the guess (and its continuation).
    if (!coarse_->converged) warn("starting from " + coarse_->source + ", which did not converge");
    if (std::string w = mesh::transferVolumeWarning(transfer, coarse_->source); !w.empty()) warn(w);
    info(mesh::transferNote(transfer, rest, coarse_->source));
    problem.continuation = nullptr;
    problem.fallbackGuess = ownGuess;
    problem.fallbackContinuation = dynamic_cast<const ContinuationSource*>(initialGuess.get());
    problem.fallbackNote = coarse_->source;
    problem.startedFrom = coarse_->source;
    coarse_.reset();
  } else {
    problem.guess = ownGuess();
  }
  if (problem.guess.size() != 3 * rest.nodeCount())
    fail(initialGuess, "the initial guess has " + std::to_string(problem.guess.size() / 3) +
                           " nodes, the mesh " + std::to_string(rest.nodeCount()));

  SolveProgress progress(stage);
  StageReporting reporting;
  reporting.info = [this](const std::string& note) { info(note); };
  reporting.iteration = [&](const IterationRecord& r) { progress.iteration(r); };
  StageSolution solution = solveStage(problem, reporting);
  progress.summary(solution.results.solve, solution.results.unknowns);

  char line[200];
  std::snprintf(line, sizeof line, "constraint residual %.3e m over %zu conditions",
                solution.results.constraints.maxResidual, solution.results.constraints.perCondition.size());
  info(line);
  std::snprintf(line, sizeof line, "peak resident memory %.0f MiB", solution.results.peakResidentMiB);
  info(line);
  if (!solution.results.solve.converged)
    context.markNotConverged(path() + ": " + solution.results.solve.message);
  setSolution(std::move(solution.positions), std::move(solution.results));
}

const TetMesh& MechanicalState::mesh() const { return haveRest_ ? rest_ : topology->mesh(); }

Vector MechanicalState::initialPositions(const TetMesh& rest) const {
  if (!solved_)
    fail("initialGuess",
         "state " + path() +
             " is used as a starting point before it was solved: it must come earlier in the scene");
  if (rest.nodeCount() * 3 != positions_.size())
    fail("state " + path() + " has " + std::to_string(positions_.size() / 3) +
         " nodes, the stage starting from it has " + std::to_string(rest.nodeCount()));
  return positions_;
}

std::vector<const MechanicalState*> MechanicalState::unconvergedUpstream() const {
  std::vector<const MechanicalState*> found;
  std::set<const MechanicalState*> seen{this};
  std::vector<const MechanicalState*> todo{this};
  while (!todo.empty()) {
    const MechanicalState* s = todo.front();
    todo.erase(todo.begin());
    const MechanicalState* rest = s->restFrom.get();
    const MechanicalState* guess = dynamic_cast<const MechanicalState*>(s->initialGuess.get());
    for (const MechanicalState* up : {rest, guess}) {
      if (!up || !seen.insert(up).second) continue;
      if (up->solved() && !up->converged()) found.push_back(up);
      todo.push_back(up);
    }
  }
  return found;
}

void MechanicalState::setSolution(Vector positions, StageResults results) {
  positions_ = std::move(positions);
  results_ = std::move(results);
  solved_ = true;
}

}  // namespace sutura
