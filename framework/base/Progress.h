#pragma once
// Progress of the phases that can take a while (mesh generation, stage set-up, Newton
// iterations, export), on stderr. One process-wide mode, set by the program:
//   Lines   one line per event (logs, pipes; the default)
//   Redraw  one line redrawn in place (a terminal); a message or a result line replaces it
//   Quiet   nothing (regression runs, the Python module)
//   Progress::event("breast", "generating the mesh (resolution 6)");
// prints "[breast] generating the mesh (resolution 6)".
#include <string>

namespace sutura {

class Progress {
 public:
  enum class Mode { Lines, Redraw, Quiet };
  static void setMode(Mode mode);
  static Mode mode();
  // One event of `phase` (a component or stage name).
  static void event(const std::string& phase, const std::string& text);
  // A line that stays (a solver's summary): printed in Lines and Redraw modes.
  static void line(const std::string& phase, const std::string& text);
  // Removes a redrawn line so that other output starts on a clean line (Redraw only).
  static void clear();
};

}  // namespace sutura
