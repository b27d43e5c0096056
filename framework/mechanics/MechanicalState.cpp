#include "framework/mechanics/MechanicalState.h"

#include <set>

#include "framework/mechanics/SolverComponent.h"
#include "framework/mechanics/StageSolve.h"

namespace sutura {

void MechanicalState::init() {
  if (!node()) return;
  if (!node()->findOneComponent<SolverComponent>())
    fail("node '" + node()->path() + "' has a MechanicalState but no solver: add one, e.g. <KinsolSolver/>");
  if (restFrom && restFrom.get() == this) fail(restFrom, "a state cannot be its own rest shape");
  if (restFrom && restFrom->topology.get() &&
      restFrom->topology->mesh().nodeCount() != topology->mesh().nodeCount())
    fail(restFrom, "state " + restFrom->path() + " has " +
                       std::to_string(restFrom->topology->mesh().nodeCount()) +
                       " nodes but this state's mesh has " + std::to_string(topology->mesh().nodeCount()));
}

void MechanicalState::run(RunContext& context) { solveStage(*this, context); }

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
