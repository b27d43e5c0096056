#include "framework/base/Progress.h"

#include <iostream>

namespace sutura {
namespace {

Progress::Mode currentMode = Progress::Mode::Lines;
bool lineOpen = false;  // a redrawn line is on the terminal

}  // namespace

void Progress::setMode(Mode mode) {
  clear();
  currentMode = mode;
}

Progress::Mode Progress::mode() { return currentMode; }

void Progress::event(const std::string& phase, const std::string& text) {
  const std::string shown = phase.empty() ? text : "[" + phase + "] " + text;
  switch (currentMode) {
    case Mode::Quiet:
      return;
    case Mode::Lines:
      std::cerr << shown << '\n' << std::flush;
      return;
    case Mode::Redraw:
      // carriage return, then erase to the end of the line: the event replaces the last one
      std::cerr << "\r\033[K" << shown << std::flush;
      lineOpen = true;
      return;
  }
}

void Progress::line(const std::string& phase, const std::string& text) {
  if (currentMode == Mode::Quiet) return;
  clear();
  std::cerr << (phase.empty() ? text : "[" + phase + "] " + text) << '\n' << std::flush;
}

void Progress::clear() {
  if (!lineOpen) return;
  std::cerr << "\r\033[K" << std::flush;
  lineOpen = false;
}

}  // namespace sutura
