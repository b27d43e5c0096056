#include "framework/regression/SceneSnapshot.h"

#include <unistd.h>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/base/InputFile.h"
#include "framework/base/PrintableText.h"
#include "framework/core/Factory.h"
#include "framework/core/Scene.h"
#include "framework/mechanics/SolverComponent.h"
#include "framework/stage/MechanicalState.h"
#include "framework/stage/StageNaming.h"

namespace fs = std::filesystem;

namespace sutura {
namespace {

std::string solverDescription(const MechanicalState& state) {
  if (!state.node()) return "unknown";
  const auto solvers = state.node()->findComponent<SolverComponent>();
  if (solvers.empty()) return "none";
  const auto* component = dynamic_cast<const Component*>(solvers.front());
  if (!component) return "unknown";
  std::string text = component->className();
  for (const BaseData* f : component->fields())
    if (f->name() != "name" && !f->isComponentLink())
      text += " " + f->name() + "=" + referenceWord(f->valueText());
  return text;
}

StageSnapshot snapshotStage(const MechanicalState& state) {
  StageSnapshot s;
  s.name = stageName(state);
  const TetMesh& rest = state.mesh();
  s.nodes = rest.nodeCount();
  s.tetrahedra = rest.tetCount();
  s.solver = solverDescription(state);
  if (!state.solved()) {
    s.converged = false;
    s.message = "the stage was not solved";
    s.positions = rest.positions();
    return s;
  }
  const StageResults& r = state.results();
  s.converged = state.converged();
  s.message = referenceLine(r.solve.message);
  s.positions = state.positions();
  s.scalars.emplace_back("energy.total", r.totalEnergy);
  for (const TermEnergy& e : r.energies)
    s.scalars.emplace_back(referenceWord("energy." + e.component), e.energy);
  s.scalars.emplace_back("volume", deformedVolume(rest, s.positions));
  s.scalars.emplace_back("minDetF", r.minJacobian);
  s.iterations = r.solve.iterations;
  s.info.emplace_back("residualNorm", r.solve.residualNorm);
  s.info.emplace_back("constraintResidual", r.constraints.maxResidual);
  s.info.emplace_back("unknowns", r.unknowns);
  return s;
}

}  // namespace

const StageSnapshot* SceneSnapshot::stage(const std::string& name) const {
  for (const auto& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

SceneSnapshot snapshotScene(const Scene& scene, const std::vector<std::string>& stages) {
  SceneSnapshot snapshot;
  snapshot.version = SUTURA_VERSION;
  std::vector<const MechanicalState*> states;
  for (Component* c : scene.components())
    if (auto* s = dynamic_cast<const MechanicalState*>(c)) states.push_back(s);
  std::vector<std::string> known;
  for (const auto* s : states) known.push_back(stageName(*s));
  if (stages.empty()) {
    for (const auto* s : states) snapshot.stages.push_back(snapshotStage(*s));
    return snapshot;
  }
  for (const std::string& wanted : stages) {
    const MechanicalState* found = nullptr;
    for (const auto* s : states)
      if (stageName(*s) == wanted) found = s;
    if (!found) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError("the scene has no stage '" + wanted + "'" + didYouMean(wanted, known) +
                       " (stages: " + (list.empty() ? "none" : list) + ")");
    }
    snapshot.stages.push_back(snapshotStage(*found));
  }
  return snapshot;
}

}  // namespace sutura
