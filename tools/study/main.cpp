// sutura-study: the breast model's studies (issue 5, "Studies"), as one program.
//   sutura-study convergence [SCENE...] [--resolutions 4,6,8,10] [--solver kinsol|dr|cg] [--set ...] [--out
//   FILE] sutura-study symmetry    [SCENE] [--solver ...] [--set ...] [--out FILE] sutura-study sweep [SCENE]
//   [--solver ...] [--set ...] [--out FILE] sutura-study speed       [SCENE...] [--resolutions 6,25]
//   [--solver ...] [--set ...] [--out FILE]
// Reports default to out/studies/<study>.md under the working directory (the published ones
// in docs/studies/ are written with --out); one progress line per run on stderr.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "framework/base/Error.h"
#include "tools/study/Studies.h"
#include "tools/study/StudyTables.h"

namespace {

const char* kUsage =
    "usage: sutura-study convergence|symmetry|sweep|speed|families [SCENE...] [options]\n"
    "  convergence  each scene (default: the three paper scenes) at several resolutions, differences to the finest\n"
    "  symmetry     the symmetric scene mirrored x -> -x onto itself, max error per stage\n"
    "  sweep        alphaR sweep (alphaL = 30, theta = signed mean) and theta sweep (alphaL = alphaR = 30)\n"
    "  speed        each scene (default: the three paper scenes) at its own resolution and at ~100k tetrahedra\n"
    "               (resolutions 0,25; 0 = the scene's own): time per stage split into setup, assembly, linear solves\n"
    "  families     each scene (default: the three paper scenes) on the generated mesh family and on a Gmsh\n"
    "               family (tools/study/geometries/SCENE.geo, gmsh run at study time): successive and\n"
    "               cross-family differences, orders, Richardson values\n"
    "options:\n"
    "  --resolutions 4,6,8,10   BreastGeometry resolutions (convergence, speed, families)\n"
    "  --sizes 9,6.5,4.8,3.6    Gmsh mesh sizes h in mm (families; resolutions 10,14,19,25 there)\n"
    "  --layers-per-resolution X  families: generated angularLayers = 8 round(X resolution / 8)\n"
    "  --gmsh-grade G             families: Gmsh meshes graded to h/G at the singular lines (1 = uniform)\n"
    "  --rim-grading G            families: the generated family's BreastGeometry rimGrading (1 = uniform)\n"
    "  --coarse LEVEL           speed: start the stages from coarse levels, as `sutura run --coarse`\n"
    "                           (auto, or PATH.FIELD=VALUE[;...]; repeatable, coarsest first)\n"
    "  --solver kinsol|dr|cg    replace every stage's solver element\n"
    "  --set node/comp.field=v  override applied to every run (repeatable)\n"
    "  --out FILE               report file (default out/studies/<study>.md; docs/studies/ holds the published ones)\n"
    "  --help                   this text\n"
    "Default scenes are those of the source tree; scene paths given are relative to the working directory.\n"
    "Exit codes: 0 every run converged, 1 a run did not converge or a scene is missing (no report then), 2 usage.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace sutura::study;
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string study = argv[1];
  try {
    const StudyOptions options = parseStudyOptions(std::vector<std::string>(argv + 2, argv + argc));
    if (options.help) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    const std::string command = commandLine(argc, argv);
    if (study == "convergence") return runConvergenceStudy(options, command);
    if (study == "symmetry") return runSymmetryStudy(options, command);
    if (study == "sweep") return runSweepStudy(options, command);
    if (study == "speed") return runSpeedStudy(options, command);
    if (study == "families") return runFamiliesStudy(options, command);
    std::fprintf(stderr, "sutura-study: unknown study '%s'\n%s", study.c_str(), kUsage);
    return 2;
  } catch (const sutura::InputError& e) {
    std::fprintf(stderr, "sutura-study: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sutura-study: %s\n", e.what());
    return 2;
  }
}
