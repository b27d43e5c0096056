#pragma once
// The command line every study subcommand shares:
//   [SCENE...] [--solver kinsol|dr|cg] [--set node/component.field=value]... [--out FILE]
//   [--resolutions 4,6,8,10] [--sizes 9,6.5,4.8,3.6] [--layers-per-resolution X] [--gmsh-grade G]
//   [--rim-grading G] [--coarse LEVEL]...
#include <string>
#include <vector>

namespace sutura::study {

struct StudyOptions {
  std::vector<std::string> scenes;
  std::string solverElement;           // "" = the scene's own
  std::vector<std::string> overrides;  // applied to every run
  std::string out;                     // "" = defaultReport(study): out/studies/<study>.md
  std::vector<int> resolutions;        // convergence, speed, families (generated family)
  std::vector<double> sizes;           // families: Gmsh mesh sizes h in mm
  double layersPerResolution = 0;  // families: generated angularLayers = 8 round(x r / 8); 0 = the scene's
  double gmshGrade = 1;   // families: Gmsh size h/G at the singular lines (breast_body.geo); 1 = uniform
  double rimGrading = 1;  // families: the generated family's BreastGeometry rimGrading; 1 = uniform
  std::vector<std::string> coarse;  // speed: coarse levels as `sutura run --coarse`, coarsest first
  bool help = false;                // --help after the subcommand
};

// Throws std::invalid_argument with a message on a bad argument.
StudyOptions parseStudyOptions(const std::vector<std::string>& args);
// SUTURA_SOURCE_DIR/relative: the default scenes are found from any working directory.
std::string sourcePath(const std::string& relative);
// out/studies/<study>.md under the working directory, like `sutura run`'s out/: never into
// the tracked docs/studies/ unless asked with --out.
std::string defaultReport(const std::string& study);

}  // namespace sutura::study
