#include "tools/cli/Usage.h"

namespace sutura::cli {

std::string usageText() {
  return R"(sutura: scene-graph simulation of soft tissue (first model: breast reduction surgery)

usage:
  sutura run [SCENE] [--set PATH.FIELD=VALUE]... [--coarse LEVEL]... [--out DIR]
        load, check and run a scene. Results go to DIR (default out/<scene name>),
        written to a temporary folder and renamed into place when the run ends.
        Without SCENE: the default scene of the source tree.
  sutura check SCENE [--set PATH.FIELD=VALUE]...
        parse, link and initialise the scene (meshes are built and their quality
        printed); solve nothing, write nothing.
  sutura components [--plugin NAME]...
        every component, one line each.
  sutura help COMPONENT [--plugin NAME]...
        every field of a component: type, default, unit, limits, help.
  sutura regress [ARGS]...
        scene regression tests against tests/references/.
  sutura --help | --version

trust options (run, check, components, help):
  --no-plugins          refuse every <RequiredPlugin> (for scenes from others)
  --plugin-dir DIR      also load plugins from DIR; a scene's own folder is never
                        searched: a plugin is code, loading one is trusting it
  --max-input-mib N     the size limit of one mesh or input file (default 256)

--set node/component.field=value overrides a field of the scene, e.g.
  --set sag/NeoHookean.mu=2000   (the path as in the scene: node names, then the
  component's name, which is its type unless it was given a name)

--coarse PATH.FIELD=VALUE[;PATH.FIELD=VALUE...] solves the scene on a coarser mesh
  first (grid sequencing): the same scene with these overrides added, its stages
  only; each stage then starts from its coarse solution, interpolated, instead of
  its initial guess. Several --coarse: several levels, coarsest first. For large
  meshes, e.g. --set breast.resolution=25 --coarse breast.resolution=13 (Newton
  iterations about as on the coarse mesh; docs/studies/speed.md, "Grid sequencing").
  --coarse auto: the scene's generated meshes at half their resolution. Without
  --coarse, a scene with a stage of at least 20000 tetrahedra gets --coarse auto
  when its meshes can say what is coarser; --coarse none: no coarse level.

exit codes: 0 success; 1 scene or input error (the message names file:line);
  2 usage error; 3 a solver did not converge (the last state is still written);
  4 internal error (a defect of sutura: please report it).
)";
}

std::string versionText() { return std::string("sutura ") + SUTURA_VERSION; }

}  // namespace sutura::cli
