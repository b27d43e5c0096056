#pragma once
// A hand-written SVG line plot: one or more panels side by side, each with axes, ticks at
// round numbers, axis labels, a title and a legend; series drawn as lines with markers.
#include <string>
#include <vector>

namespace sutura::study {

struct PlotSeries {
  std::string label;
  std::string colour;  // CSS colour
  bool dashed = false;
  std::vector<double> x, y;
};

struct PlotPanel {
  std::string title, xLabel, yLabel;
  std::vector<PlotSeries> series;
};

// The whole picture: panels in a row, `title` above them.
std::string svgLinePlot(const std::string& title, const std::vector<PlotPanel>& panels);

}  // namespace sutura::study
