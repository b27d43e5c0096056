#include "tools/study/SvgLinePlot.h"
#include "framework/io/PlotTicks.h"
#include "framework/io/XmlText.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace sutura::study {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

}  // namespace

std::string svgLinePlot(const std::string& title, const std::vector<PlotPanel>& panels) {
  const double panelWidth = 420, panelHeight = 320, left = 70, right = 20, top = 60, bottom = 60,
               legendHeight = 24;
  const double width = panels.size() * (left + panelWidth + right);
  size_t maxSeries = 0;
  for (const auto& p : panels) maxSeries = std::max(maxSeries, p.series.size());
  const double height = top + panelHeight + bottom + legendHeight * ((maxSeries + 1) / 2) + 10;
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) + "\" height=\"" +
                  num(height) + "\" viewBox=\"0 0 " + num(width) + " " + num(height) +
                  "\" font-family=\"sans-serif\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + num(width / 2) +
       "\" y=\"24\" text-anchor=\"middle\" font-size=\"17\" font-weight=\"bold\">" + xmlEscape(title) +
       "</text>\n";
  for (size_t k = 0; k < panels.size(); ++k) {
    const PlotPanel& p = panels[k];
    const double x0 = k * (left + panelWidth + right) + left, y0 = top, x1 = x0 + panelWidth,
                 y1 = y0 + panelHeight;
    double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
    for (const auto& ser : p.series)
      for (size_t i = 0; i < ser.x.size(); ++i) {
        if (!std::isfinite(ser.y[i])) continue;
        xmin = std::min(xmin, ser.x[i]);
        xmax = std::max(xmax, ser.x[i]);
        ymin = std::min(ymin, ser.y[i]);
        ymax = std::max(ymax, ser.y[i]);
      }
    if (!std::isfinite(xmin)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
    if (xmax - xmin < 1e-12) xmin -= 1, xmax += 1;
    if (ymax - ymin < 1e-12) ymin -= 1, ymax += 1;
    const double ypad = 0.08 * (ymax - ymin);
    ymin -= ypad;
    ymax += ypad;
    const double xs = tickStep(xmin, xmax, 6), ys = tickStep(ymin, ymax, 6);
    ymin = std::floor(ymin / ys) * ys;
    ymax = std::ceil(ymax / ys) * ys;
    auto X = [&](double v) { return x0 + (v - xmin) / (xmax - xmin) * panelWidth; };
    auto Y = [&](double v) { return y1 - (v - ymin) / (ymax - ymin) * panelHeight; };

    s += "<text x=\"" + num((x0 + x1) / 2) + "\" y=\"" + num(y0 - 12) +
         "\" text-anchor=\"middle\" font-size=\"14\">" + xmlEscape(p.title) + "</text>\n";
    // grid and ticks
    for (double v : ticksWithin(xmin, xmax, xs)) {
      s += "<line x1=\"" + num(X(v)) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(X(v)) + "\" y2=\"" + num(y1) +
           "\" stroke=\"#e4e4e4\"/>\n";
      s += "<line x1=\"" + num(X(v)) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(X(v)) + "\" y2=\"" +
           num(y1 + 5) + "\" stroke=\"black\"/>\n";
      s += "<text x=\"" + num(X(v)) + "\" y=\"" + num(y1 + 19) +
           "\" text-anchor=\"middle\" font-size=\"12\">" + tickLabel(v, xs) + "</text>\n";
    }
    for (double v : ticksWithin(ymin, ymax, ys)) {
      s += "<line x1=\"" + num(x0) + "\" y1=\"" + num(Y(v)) + "\" x2=\"" + num(x1) + "\" y2=\"" + num(Y(v)) +
           "\" stroke=\"#e4e4e4\"/>\n";
      s += "<line x1=\"" + num(x0 - 5) + "\" y1=\"" + num(Y(v)) + "\" x2=\"" + num(x0) + "\" y2=\"" +
           num(Y(v)) + "\" stroke=\"black\"/>\n";
      s += "<text x=\"" + num(x0 - 8) + "\" y=\"" + num(Y(v) + 4) +
           "\" text-anchor=\"end\" font-size=\"12\">" + tickLabel(v, ys) + "</text>\n";
    }
    if (ymin < 0 && ymax > 0)
      s += "<line x1=\"" + num(x0) + "\" y1=\"" + num(Y(0)) + "\" x2=\"" + num(x1) + "\" y2=\"" + num(Y(0)) +
           "\" stroke=\"#999\" stroke-width=\"1\"/>\n";
    s += "<rect x=\"" + num(x0) + "\" y=\"" + num(y0) + "\" width=\"" + num(panelWidth) + "\" height=\"" +
         num(panelHeight) + "\" fill=\"none\" stroke=\"black\"/>\n";
    s += "<text x=\"" + num((x0 + x1) / 2) + "\" y=\"" + num(y1 + 40) +
         "\" text-anchor=\"middle\" font-size=\"13\">" + xmlEscape(p.xLabel) + "</text>\n";
    s += "<text transform=\"translate(" + num(x0 - 48) + "," + num((y0 + y1) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">" + xmlEscape(p.yLabel) + "</text>\n";
    // series
    for (size_t j = 0; j < p.series.size(); ++j) {
      const PlotSeries& ser = p.series[j];
      std::string points;
      for (size_t i = 0; i < ser.x.size(); ++i)
        if (std::isfinite(ser.y[i])) points += num(X(ser.x[i])) + "," + num(Y(ser.y[i])) + " ";
      s += "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + ser.colour +
           "\" stroke-width=\"2\"" + (ser.dashed ? " stroke-dasharray=\"6,4\"" : "") + "/>\n";
      for (size_t i = 0; i < ser.x.size(); ++i)
        if (std::isfinite(ser.y[i]))
          s += "<circle cx=\"" + num(X(ser.x[i])) + "\" cy=\"" + num(Y(ser.y[i])) + "\" r=\"3.5\" fill=\"" +
               ser.colour + "\"/>\n";
      // legend below the panel, two entries a row
      const double lx = x0 + (j % 2) * panelWidth / 2, ly = y1 + 58 + (j / 2) * legendHeight;
      s += "<line x1=\"" + num(lx) + "\" y1=\"" + num(ly) + "\" x2=\"" + num(lx + 28) + "\" y2=\"" + num(ly) +
           "\" stroke=\"" + ser.colour + "\" stroke-width=\"2\"" +
           (ser.dashed ? " stroke-dasharray=\"6,4\"" : "") + "/>\n";
      s += "<circle cx=\"" + num(lx + 14) + "\" cy=\"" + num(ly) + "\" r=\"3.5\" fill=\"" + ser.colour +
           "\"/>\n";
      s += "<text x=\"" + num(lx + 34) + "\" y=\"" + num(ly + 4) + "\" font-size=\"12\">" +
           xmlEscape(ser.label) + "</text>\n";
    }
  }
  s += "</svg>\n";
  return s;
}

}  // namespace sutura::study
