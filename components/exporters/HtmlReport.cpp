#include "components/exporters/HtmlReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "components/exporters/ExporterSupport.h"
#include "framework/io/Json.h"
#include "framework/io/PlotTicks.h"
#include "framework/io/XmlText.h"
#include "framework/stage/MechanicalState.h"
#include "framework/stage/StageNaming.h"

namespace sutura {
namespace {

std::string num(double v, const char* format = "%.6g") {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// An SVG file's <svg> element, for inlining (without the XML declaration).
std::string inlineSvg(const std::string& svg) {
  const auto at = svg.find("<svg");
  return at == std::string::npos ? std::string() : svg.substr(at);
}

// ---- metrics as tables -----------------------------------------------------------

std::string valueHtml(const JsonValue& v);

// The flags that mark a result as not to be trusted: an unconverged stage, or one that
// starts from an unconverged stage. Other flags read plainly.
bool badNews(const std::string& key, const JsonValue& v) {
  if (v.type() != JsonValue::Type::Bool) return false;
  return (key == "converged" && !v.asBool()) || (key == "startsFromUnconverged" && v.asBool());
}

std::string objectTable(const JsonObject& o) {
  std::string out = "<table>";
  for (const auto& [key, value] : o.items())
    out += "<tr><th>" + xmlEscape(key) + "</th><td>" +
           (badNews(key, value) ? "<b class=\"bad\">" + valueHtml(value) + "</b>" : valueHtml(value)) +
           "</td></tr>";
  return out + "</table>";
}

std::string valueHtml(const JsonValue& v) {
  switch (v.type()) {
    case JsonValue::Type::Null:
      return "&ndash;";
    case JsonValue::Type::Bool:
      return v.asBool() ? "true" : "false";
    case JsonValue::Type::Integer:
      return std::to_string(v.asInteger());
    case JsonValue::Type::Number:
      return num(v.asDouble());
    case JsonValue::Type::String:
      return xmlEscape(v.asString());
    case JsonValue::Type::Object:
      return objectTable(v.asObject());
    case JsonValue::Type::Array: {
      const JsonArray& a = v.asArray();
      const bool objects = !a.empty() && std::all_of(a.begin(), a.end(), [](const JsonValue& e) {
        return e.type() == JsonValue::Type::Object;
      });
      if (!objects) {
        std::string out = "[";
        for (std::size_t i = 0; i < a.size(); ++i) out += (i ? ", " : "") + valueHtml(a[i]);
        return out + "]";
      }
      // A list of records: one row each, one column per key (first-seen order).
      std::vector<std::string> columns;
      for (const JsonValue& e : a)
        for (const auto& [key, value] : e.asObject().items())
          if (std::find(columns.begin(), columns.end(), key) == columns.end()) columns.push_back(key);
      std::string out = "<table><tr>";
      for (const auto& c : columns) out += "<th>" + xmlEscape(c) + "</th>";
      out += "</tr>";
      for (const JsonValue& e : a) {
        out += "<tr>";
        for (const auto& c : columns)
          out +=
              "<td>" + (e.asObject().contains(c) ? valueHtml(e.asObject().at(c)) : std::string()) + "</td>";
        out += "</tr>";
      }
      return out + "</table>";
    }
  }
  return {};
}

// ---- convergence plot ------------------------------------------------------------

struct Panel {
  double x0, y0, w, h;  // plot area, px
};

std::string axesAndLine(const Panel& p, const std::vector<double>& xs, const std::vector<double>& ys,
                        bool logScale, const std::string& label, const std::string& colour) {
  std::string out;
  std::vector<double> vs;
  for (double y : ys)
    if (std::isfinite(y) && (!logScale || y > 0)) vs.push_back(logScale ? std::log10(y) : y);
  double lo = vs.empty() ? 0 : *std::min_element(vs.begin(), vs.end());
  double hi = vs.empty() ? 1 : *std::max_element(vs.begin(), vs.end());
  if (logScale) {
    lo = std::floor(lo);
    hi = std::ceil(hi);
  }
  if (hi - lo < 1e-300 || !(hi > lo)) {
    const double pad = std::max(std::abs(hi) * 1e-6, 1e-12);
    lo -= pad;
    hi += pad;
  }
  const double xmin = xs.empty() ? 0 : xs.front(), xmax = xs.empty() ? 1 : std::max(xs.back(), xmin + 1);
  auto X = [&](double x) { return p.x0 + (x - xmin) / (xmax - xmin) * p.w; };
  auto Y = [&](double v) { return p.y0 + p.h - (v - lo) / (hi - lo) * p.h; };
  out += "<rect x=\"" + num(p.x0) + "\" y=\"" + num(p.y0) + "\" width=\"" + num(p.w) + "\" height=\"" +
         num(p.h) + "\" fill=\"#fbfbfb\" stroke=\"#888\"/>";
  out += "<text x=\"" + num(p.x0 + p.w / 2) + "\" y=\"" + num(p.y0 - 8) +
         "\" text-anchor=\"middle\" font-size=\"13\">" + xmlEscape(label) + "</text>";
  // y ticks: decades on a log scale, five steps otherwise
  std::vector<double> ticks;
  if (logScale) {
    const int step = std::max(1, static_cast<int>(std::ceil((hi - lo) / 6)));
    for (double t = lo; t <= hi + 1e-9; t += step) ticks.push_back(t);
  } else {
    // round values (1, 2, 5 x 10^k) with the axis widened to the ticks around the data
    const double step = tickStep(lo, hi, 4);
    lo = std::floor(lo / step) * step;
    hi = std::ceil(hi / step) * step;
    ticks = ticksWithin(lo, hi, step);
  }
  for (double t : ticks) {
    out += "<line x1=\"" + num(p.x0) + "\" x2=\"" + num(p.x0 + p.w) + "\" y1=\"" + num(Y(t)) + "\" y2=\"" +
           num(Y(t)) + "\" stroke=\"#e2e2e2\"/>";
    out += "<text x=\"" + num(p.x0 - 4) + "\" y=\"" + num(Y(t) + 4) +
           "\" text-anchor=\"end\" font-size=\"10\">" +
           (logScale ? "1e" + num(t, "%.0f") : tickLabel(t, ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0)) +
           "</text>";
  }
  // x ticks: iterations
  const int n = static_cast<int>(xmax - xmin);
  const int step = std::max(1, n / 10);
  for (int i = static_cast<int>(xmin); i <= static_cast<int>(xmax); i += step)
    out += "<text x=\"" + num(X(i)) + "\" y=\"" + num(p.y0 + p.h + 14) +
           "\" text-anchor=\"middle\" font-size=\"10\">" + std::to_string(i) + "</text>";
  out += "<text x=\"" + num(p.x0 + p.w / 2) + "\" y=\"" + num(p.y0 + p.h + 30) +
         "\" text-anchor=\"middle\" font-size=\"11\">iteration</text>";
  std::string points;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!std::isfinite(ys[i]) || (logScale && ys[i] <= 0)) continue;
    const double v = logScale ? std::log10(ys[i]) : ys[i];
    points += num(X(xs[i])) + "," + num(Y(v)) + " ";
    out +=
        "<circle cx=\"" + num(X(xs[i])) + "\" cy=\"" + num(Y(v)) + "\" r=\"2.5\" fill=\"" + colour + "\"/>";
  }
  out += "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\"/>";
  return out;
}

}  // namespace

std::string convergencePlotSvg(const std::vector<IterationRecord>& history, int width, int height) {
  std::vector<double> it, energy, residual;
  for (const auto& r : history) {
    it.push_back(r.iteration);
    energy.push_back(r.energy);
    residual.push_back(r.residualNorm);
  }
  const double left = 90, gap = 110, top = 26, bottom = 40;
  const double w = (width - left - gap - 20) / 2.0, h = height - top - bottom;
  std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) +
                    "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) +
                    " " + std::to_string(height) + "\" font-family=\"sans-serif\">";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>";
  if (history.empty()) {
    out += "<text x=\"20\" y=\"40\" font-size=\"13\">no iterations recorded</text></svg>";
    return out;
  }
  out += axesAndLine({left, top, w, h}, it, energy, false, "energy E (J)", "#1f5fa8");
  out += axesAndLine({left + w + gap, top, w, h}, it, residual, true, "residual max |grad E| (N), log scale",
                     "#b8432f");
  return out + "</svg>";
}

void writeHtmlReport(const Scene& scene, RunContext& context, const std::vector<std::string>& overrides) {
  // metrics.json as written, when the scene has a MetricsExporter
  JsonValue metrics;
  for (const OutputRecord& o : context.outputs())
    if (o.kind == "metrics" && metrics.isNull()) {
      try {
        metrics = parseJson(readFile(context.outputFile(o.file)));
      } catch (const JsonError&) {
      }
    }
  const JsonObject* stageMetrics = nullptr;
  if (metrics.type() == JsonValue::Type::Object && metrics.asObject().contains("stages") &&
      metrics.asObject().at("stages").type() == JsonValue::Type::Object)
    stageMetrics = &metrics.asObject().at("stages").asObject();

  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>sutura report: " +
       xmlEscape(std::filesystem::path(scene.file()).filename().string()) + "</title>\n<style>\n";
  h +=
      "body{font-family:sans-serif;margin:24px;max-width:1400px;color:#222}"
      "h1{font-size:22px}h2{font-size:19px;border-bottom:1px solid #ccc;margin-top:32px}h3{font-size:15px}"
      "table{border-collapse:collapse;font-size:12px;margin:2px 0}th,td{border:1px solid #ddd;padding:2px 6px;"
      "text-align:left;vertical-align:top}th{background:#f3f3f3;font-weight:normal;color:#444}"
      ".ok{color:#17702f;font-weight:bold}.bad{color:#b00020;font-weight:bold}"
      ".warn{background:#fff4d6;border-left:4px solid #e0a100;padding:6px 10px;margin:6px 0}"
      ".pictures svg{max-width:48%;height:auto;border:1px solid #ddd;margin:0 8px 8px 0}"
      ".plot svg{max-width:100%;height:auto}code{background:#f3f3f3;padding:0 3px}\n";
  h += "</style></head><body>\n";
  h += "<h1>sutura " + std::string(SUTURA_VERSION) + " &mdash; " + xmlEscape(scene.file()) + "</h1>\n";
  h += "<p>" +
       std::string(context.converged() ? "<span class=\"ok\">converged</span>"
                                       : "<span class=\"bad\">NOT CONVERGED</span>") +
       "</p>\n";
  for (const auto& r : context.notConvergedReasons()) h += "<div class=\"warn\">" + xmlEscape(r) + "</div>\n";
  if (!overrides.empty()) {
    h += "<p>overrides: ";
    for (const auto& o : overrides) h += "<code>--set " + xmlEscape(o) + "</code> ";
    h += "</p>\n";
  }

  std::string warnings;
  for (const Message& m : scene.messageList())
    if (m.severity != Severity::Info) warnings += "<div class=\"warn\">" + xmlEscape(m.format()) + "</div>\n";
  h += "<h2>Warnings</h2>\n" + (warnings.empty() ? std::string("<p>none</p>\n") : warnings);

  for (Component* c : scene.components()) {
    auto* s = dynamic_cast<MechanicalState*>(c);
    if (!s || !s->solved()) continue;
    const std::string stage = stageName(*s);
    const SolveReport& solve = s->results().solve;
    h += "<h2 id=\"stage-" + xmlEscape(stage) + "\">Stage " + xmlEscape(stage) + "</h2>\n<p>" +
         (s->converged() ? "<span class=\"ok\">converged</span>"
                         : "<span class=\"bad\">NOT CONVERGED</span>") +
         " &mdash; " + xmlEscape(solve.solver) + ", " + std::to_string(solve.iterations) + " iterations, " +
         num(solve.seconds, "%.3f") + " s: " + xmlEscape(solve.message) + "</p>\n";
    if (!s->results().startedFrom.empty())
      h += "<p>Started from " + xmlEscape(s->results().startedFrom) +
           ", interpolated at this stage's nodes (grid sequencing), instead of its initial guess.</p>\n";
    const std::string upstream = upstreamWarning(*s);
    if (!upstream.empty())
      h += "<div class=\"warn\">stage " + xmlEscape(stage) + " " + xmlEscape(upstream) +
           ": its start is not an equilibrium, so neither are its results</div>\n";
    std::string pictures;
    for (const OutputRecord& o : context.outputs())
      if (o.kind == "picture" && o.stage == stage)
        pictures += inlineSvg(readFile(context.outputFile(o.file)));
    if (!pictures.empty()) h += "<div class=\"pictures\">" + pictures + "</div>\n";
    h += "<h3>Convergence</h3>\n<div class=\"plot\">" + convergencePlotSvg(solve.history) + "</div>\n";
    if (stageMetrics && stageMetrics->contains(stage))
      h += "<h3>Metrics (metrics.json, SI units)</h3>\n" + valueHtml(stageMetrics->at(stage)) + "\n";
  }
  if (metrics.type() == JsonValue::Type::Object) {
    JsonObject rest;
    for (const auto& [key, value] : metrics.asObject().items())
      if (key != "stages") rest.set(key, value);
    h += "<h2>Whole run (metrics.json)</h2>\n" + objectTable(rest) + "\n";
  }
  h += "<h2>Files</h2>\n<ul>\n";
  for (const OutputRecord& o : context.outputs())
    h += "<li><a href=\"" + xmlEscape(o.file) + "\">" + xmlEscape(o.file) + "</a> (" + xmlEscape(o.kind) +
         (o.stage.empty() ? "" : ", " + xmlEscape(o.stage)) + ")</li>\n";
  h += "</ul>\n<p>ParaView: open <code>results.pvd</code> (stages as time steps) and apply "
       "<i>Warp By Vector</i> on <code>displacement</code>.</p>\n</body></html>\n";
  writeTextFile(context.outputFile(kHtmlReport), h);
  context.recordOutput({"", "report", kHtmlReport});
}

}  // namespace sutura
