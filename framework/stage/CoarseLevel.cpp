#include "framework/stage/CoarseLevel.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>

#include "framework/base/Error.h"
#include "framework/mechanics/MeshProvider.h"
#include "framework/stage/MechanicalState.h"
#include "framework/stage/StageNaming.h"

namespace sutura {

CoarseLevel parseCoarseLevel(const std::string& text) {
  CoarseLevel level;
  level.text = text;
  std::size_t from = 0;
  while (from <= text.size()) {
    const std::size_t to = std::min(text.find(';', from), text.size());
    if (to > from) level.overrides.push_back(parseFieldOverride(text.substr(from, to - from)));
    from = to + 1;
  }
  if (level.overrides.empty()) throw InputError("coarse level '" + text + "' names no PATH.FIELD=VALUE");
  return level;
}

namespace {
// Every mesh provider's overrides for a body with half the layers, joined; "" when none can.
std::string coarserOverridesOf(const Scene& fine) {
  std::string text;
  for (Component* c : fine.components())
    if (const auto* provider = dynamic_cast<const MeshProvider*>(c))
      if (std::string o = provider->coarserMeshOverrides(); !o.empty()) text += (text.empty() ? "" : ";") + o;
  return text;
}
}  // namespace

CoarseLevel automaticCoarseLevel(const Scene& fine) {
  const std::string text = coarserOverridesOf(fine);
  if (text.empty())
    throw InputError(
        "coarse level 'auto': no mesh of this scene can build its body coarser (meshes read from files, or "
        "generated with fewer than 8 layers); name the level instead, e.g. --coarse breast.file=coarser.msh");
  return parseCoarseLevel(text);
}

DefaultCoarseLevels defaultCoarseLevels(const Scene& fine, long threshold) {
  const MechanicalState* largest = nullptr;
  for (Component* c : fine.components())
    if (const auto* s = dynamic_cast<const MechanicalState*>(c))
      if (!largest || s->mesh().tets.size() > largest->mesh().tets.size()) largest = s;
  DefaultCoarseLevels result;
  if (!largest || long(largest->mesh().tets.size()) < threshold) return result;
  const std::string size = "stage " + stageName(*largest) + " has " +
                           std::to_string(largest->mesh().tets.size()) + " tetrahedra (at least " +
                           std::to_string(threshold) + ")";
  const std::string text = coarserOverridesOf(fine);
  if (text.empty()) {
    result.note = size +
                  ", but no mesh of this scene can build its body coarser: each stage starts from its "
                  "own guess (--coarse PATH.FIELD=VALUE names a coarser mesh, e.g. breast.file=coarser.msh)";
    return result;
  }
  result.levels.push_back(parseCoarseLevel(text));
  result.levels.back().optional = true;
  result.note = size + ": its stages are solved first on a coarser mesh of the same body (" + text +
                "), and each starts from there (--coarse none: from its own guess)";
  return result;
}

CoarseLevel coarseLevelFor(const std::string& text, const Scene& fine) {
  return text == "auto" ? automaticCoarseLevel(fine) : parseCoarseLevel(text);
}

void solveStagesOnly(Scene& coarse, RunContext& context, const std::string& label) {
  for (Component* c : coarse.components())
    if (auto* s = dynamic_cast<MechanicalState*>(c); s && !label.empty())
      s->setProgressLabel(label + ": " + stageName(*s));
  coarse.run(context, [](const Component& c) { return dynamic_cast<const MechanicalState*>(&c) != nullptr; });
}

void solveCoarseLevels(const std::string& scenePath, const LoadOptions& options,
                       const std::vector<CoarseLevel>& levels, Scene& fine, const CoarseLevelHooks& hooks) {
  std::unique_ptr<Scene> previous;
  std::string previousName;
  bool optional = false;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    LoadOptions levelOptions = options;
    for (const FieldOverride& o : levels[k].overrides) levelOptions.overrides.push_back(o);
    const std::string label = "coarse " + std::to_string(k + 1);
    const std::string name = "coarse level " + std::to_string(k + 1) + " (" + levels[k].text + ")";
    if (hooks.say) hooks.say(name + ": solving its stages first");
    std::unique_ptr<Scene> level;
    // Only stages run, and they write nothing: the folder is never created.
    std::unique_ptr<RunContext> context;
    try {
      level = loadScene(scenePath, levelOptions);
      if (hooks.loaded) hooks.loaded(*level);
      level->link();
      level->init();
      if (previous) handOverCoarseSolutions(*previous, *level, previousName, levels[k].optional);
      // Handed over: free its meshes before this level's solve, unless this level may fail
      // and the one before must then be handed to the fine scene.
      if (!levels[k].optional) previous.reset();
      context =
          std::make_unique<RunContext>(std::filesystem::temp_directory_path() / "sutura-coarse-level-unused",
                                       level->messages(), hooks.stderrIsTerminal);
      solveStagesOnly(*level, *context, label);
    } catch (const InputError& e) {
      if (!levels[k].optional) throw InputError(name + ": " + e.what());
      fine.messages().warning(
          name + " was not asked for and cannot be used (" + e.what() + "); " +
          (previous ? "the stages start from " + previousName : "each stage starts from its own guess"));
      break;
    }
    if (!context->converged() && hooks.say)
      hooks.say(name + " did not converge; the next level starts from its last state");
    previous = std::move(level);
    previousName = name;
    optional = levels[k].optional;
  }
  if (!previous) return;
  const int handed = handOverCoarseSolutions(*previous, fine, previousName, optional);
  if (hooks.say) hooks.say(std::to_string(handed) + " stage(s) start from " + previousName);
}

int handOverCoarseSolutions(const Scene& coarse, Scene& fine, const std::string& levelName, bool optional) {
  std::map<std::string, const MechanicalState*> solved;
  for (Component* c : coarse.components())
    if (const auto* s = dynamic_cast<const MechanicalState*>(c); s && s->solved()) solved[s->path()] = s;
  int handed = 0;
  for (Component* c : fine.components()) {
    auto* s = dynamic_cast<MechanicalState*>(c);
    if (!s) continue;
    const auto found = solved.find(s->path());
    if (found == solved.end()) continue;
    const MechanicalState& from = *found->second;
    s->startFromCoarse(
        {from.mesh(), from.positions(), from.path() + " of " + levelName, from.converged(), optional});
    ++handed;
  }
  return handed;
}

}  // namespace sutura
