#include "framework/io/SvgViewRenderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "framework/base/Error.h"
#include "framework/io/XmlText.h"

namespace sutura {

namespace {

struct Rgb {
  double r, g, b;  // 0..1
};

Rgb parseHex(const std::string& hex) {
  unsigned v = 0;
  if (hex.size() != 7 || hex[0] != '#' || std::sscanf(hex.c_str() + 1, "%6x", &v) != 1)
    throw InputError("SVG colour \"" + hex + "\" is not of the form #rrggbb");
  return Rgb{((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0};
}

std::string css(const Rgb& c) {
  auto channel = [](double x) { return static_cast<int>(std::lround(std::clamp(x, 0.0, 1.0) * 255)); };
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", channel(c.r), channel(c.g), channel(c.b));
  return buffer;
}

// Viridis, sampled at 9 points (perceptually uniform, readable in grey).
Rgb viridis(double t) {
  static const Rgb table[] = {{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
                              {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                              {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441}, {0.478, 0.821, 0.318},
                              {0.741, 0.873, 0.150}, {0.993, 0.906, 0.144}};
  constexpr int n = sizeof table / sizeof table[0];
  t = std::clamp(t, 0.0, 1.0) * (n - 1);
  int i = std::min(static_cast<int>(t), n - 2);
  double f = t - i;
  return Rgb{table[i].r + f * (table[i + 1].r - table[i].r), table[i].g + f * (table[i + 1].g - table[i].g),
             table[i].b + f * (table[i + 1].b - table[i].b)};
}

std::string px(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

std::string shortNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

struct Frame {
  Vec3 forward, right, up;
};

Frame frameOf(const SvgView& view) {
  if (view.forward.norm() == 0 || !view.forward.allFinite())
    throw InputError("SVG view \"" + view.name + "\": the viewing direction is zero or not finite");
  Frame f;
  f.forward = view.forward.normalized();
  Vec3 right = f.forward.cross(view.up);
  if (right.norm() < 1e-12)
    throw InputError("SVG view \"" + view.name + "\": the up vector is parallel to the viewing direction");
  f.right = right.normalized();
  f.up = f.right.cross(f.forward);
  return f;
}

}  // namespace

double niceScaleBarLength(double extentMetres) {
  if (!(extentMetres > 0) || !std::isfinite(extentMetres)) return 1e-3;
  double target = extentMetres / 4;  // m
  double decade = std::pow(10.0, std::floor(std::log10(target)));
  double best = decade;
  for (double m : {1.0, 2.0, 5.0})
    if (m * decade <= target * (1 + 1e-12)) best = m * decade;
  return best;
}

std::vector<int> paintersOrder(const Eigen::Matrix3Xd& points,
                               const std::vector<std::array<int, 3>>& triangles, const SvgView& view) {
  Frame f = frameOf(view);
  std::vector<double> depth(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    Vec3 c = Vec3::Zero();
    for (int n : triangles[t]) c += points.col(n);
    depth[t] = f.forward.dot(c / 3);
  }
  std::vector<int> order(triangles.size());
  std::iota(order.begin(), order.end(), 0);
  // Farthest first (largest depth along forward), so nearer triangles paint over them.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[a] > depth[b]; });
  return order;
}

std::vector<std::string> wrapSvgText(const std::string& text, std::size_t maxChars, std::size_t maxLines) {
  std::vector<std::string> lines;
  std::string current;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t space = text.find(' ', at);
    std::string word = text.substr(at, space == std::string::npos ? std::string::npos : space - at);
    at = space == std::string::npos ? text.size() : space + 1;
    if (word.empty()) continue;
    while (word.size() > maxChars) {  // a word longer than a line: cut it
      if (!current.empty()) lines.push_back(std::move(current)), current.clear();
      lines.push_back(word.substr(0, maxChars));
      word.erase(0, maxChars);
    }
    if (!current.empty() && current.size() + 1 + word.size() > maxChars)
      lines.push_back(std::move(current)), current.clear();
    current += (current.empty() ? "" : " ") + word;
  }
  if (!current.empty()) lines.push_back(std::move(current));
  if (maxLines > 0 && lines.size() > maxLines) {
    lines.resize(maxLines);
    std::string& last = lines.back();
    while (last.size() + 4 > maxChars && last.size() > 0) last.pop_back();
    last += " ...";
  }
  return lines;
}

std::string renderSvgView(const Eigen::Matrix3Xd& points, const std::vector<std::array<int, 3>>& triangles,
                          const SvgView& view, const std::vector<SvgPolyline>& polylines,
                          const SvgRenderOptions& options) {
  const Frame f = frameOf(view);
  if (!points.allFinite())
    throw InputError("SVG view \"" + view.name + "\": a point coordinate is not finite");
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int n : triangles[t])
      if (n < 0 || n >= points.cols())
        throw InputError("SVG view \"" + view.name + "\": triangle " + std::to_string(t) + " uses node " +
                         std::to_string(n) + " of " + std::to_string(points.cols()));
  const bool coloured = !options.triangleValues.empty();
  if (coloured && options.triangleValues.size() != triangles.size())
    throw InputError("SVG view \"" + view.name + "\": " + std::to_string(options.triangleValues.size()) +
                     " colour values for " + std::to_string(triangles.size()) + " triangles");
  for (const auto& line : polylines)
    for (const auto& p : line.points)
      if (!p.allFinite()) throw InputError("SVG view \"" + view.name + "\": a polyline point is not finite");
  const Rgb base = parseHex(options.baseColour);

  // Picture layout: title band on top, scale bar band at the bottom, legend on the right.
  const double W = options.widthPx, H = options.heightPx;
  // The warning, wrapped to the picture's width: "NOT CONVERGED" alone on its first line
  // (bold, 15 px: about 9 px a character), the reason below it (13 px: about 7 px).
  std::vector<std::string> warningLines;
  if (!options.warning.empty()) {
    std::string head = options.warning, reason;
    if (const auto colon = head.find(": "); colon != std::string::npos && colon < 40) {
      reason = head.substr(colon + 2);
      head.resize(colon);
    }
    warningLines =
        wrapSvgText(head, static_cast<std::size_t>(std::max(8.0, (options.widthPx - 24) / 9.0)), 2);
    for (const auto& l :
         wrapSvgText(reason, static_cast<std::size_t>(std::max(8.0, (options.widthPx - 24) / 7.0)), 4))
      warningLines.push_back(l);
  }
  const std::size_t headLines = warningLines.empty() ? 0 : std::min<std::size_t>(warningLines.size(), 1);
  const double top = 44 + 18.0 * static_cast<double>(warningLines.size()), bottom = 48, left = 24;
  // The legend band fits its longest label (12 px sans-serif: about 7 px a character).
  std::size_t longestLabel = 0;
  for (const auto& line : polylines) longestLabel = std::max(longestLabel, line.label.size());
  const double right =
      coloured || longestLabel > 0 ? std::max(120.0, 12 + 24 + 7.0 * double(longestLabel) + 8) : 24;
  const double drawW = std::max(10.0, W - left - right), drawH = std::max(10.0, H - top - bottom);

  // Bounds of everything drawn, in picture coordinates (right, up).
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  auto grow = [&](const Vec3& p) {
    double u = f.right.dot(p), v = f.up.dot(p);
    xmin = std::min(xmin, u), xmax = std::max(xmax, u), ymin = std::min(ymin, v), ymax = std::max(ymax, v);
  };
  for (const auto& tri : triangles)
    for (int n : tri) grow(points.col(n));
  for (const auto& line : polylines)
    for (const auto& p : line.points) grow(p);
  if (xmin > xmax) xmin = xmax = ymin = ymax = 0;  // nothing to draw
  double spanX = std::max(xmax - xmin, 1e-9), spanY = std::max(ymax - ymin, 1e-9);
  double scale =
      options.pixelsPerMetre > 0 ? options.pixelsPerMetre : 0.92 * std::min(drawW / spanX, drawH / spanY);
  double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
  auto screenX = [&](const Vec3& p) { return left + drawW / 2 + (f.right.dot(p) - cx) * scale; };
  auto screenY = [&](const Vec3& p) { return top + drawH / 2 - (f.up.dot(p) - cy) * scale; };

  double vmin = options.colourMin, vmax = options.colourMax;
  if (coloured && !(vmin < vmax)) {
    vmin = INFINITY, vmax = -INFINITY;
    for (double v : options.triangleValues)
      if (std::isfinite(v)) vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    if (!(vmin <= vmax)) vmin = 0, vmax = 1;
  }

  // Light in world coordinates.
  Vec3 light = (options.light.x() * f.right + options.light.y() * f.up - options.light.z() * f.forward);
  if (light.norm() == 0) throw InputError("SVG view \"" + view.name + "\": the light direction is zero");
  light.normalize();

  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
         std::to_string(options.widthPx) + "\" height=\"" + std::to_string(options.heightPx) +
         "\" viewBox=\"0 0 " + std::to_string(options.widthPx) + " " + std::to_string(options.heightPx) +
         "\">\n";
  out += "  <rect x=\"0\" y=\"0\" width=\"" + px(W) + "\" height=\"" + px(H) + "\" fill=\"#ffffff\"/>\n";
  if (!options.title.empty())
    out += "  <text x=\"" + px(W / 2) +
           "\" y=\"26\" font-family=\"sans-serif\" font-size=\"17\" text-anchor=\"middle\">" +
           xmlEscape(options.title) + "</text>\n";
  if (!warningLines.empty()) {
    for (std::size_t i = 0; i < warningLines.size(); ++i)
      out += "  <text id=\"warning" + (i ? std::to_string(i) : std::string()) + "\" x=\"" + px(W / 2) +
             "\" y=\"" + px(48 + 18.0 * double(i)) +
             "\" font-family=\"sans-serif\" fill=\"#d00000\" text-anchor=\"middle\"" +
             (i < headLines ? " font-size=\"15\" font-weight=\"bold\"" : " font-size=\"13\"") + ">" +
             xmlEscape(warningLines[i]) + "</text>\n";
  }

  out += "  <g id=\"surface\" stroke-linejoin=\"round\">\n";
  for (int t : paintersOrder(points, triangles, view)) {
    const auto& tri = triangles[static_cast<std::size_t>(t)];
    Vec3 a = points.col(tri[0]), b = points.col(tri[1]), c = points.col(tri[2]);
    Vec3 n = (b - a).cross(c - a);
    if (n.norm() == 0) continue;  // degenerate: nothing to see
    n.normalize();
    bool facesViewer = n.dot(f.forward) < 0;
    if (options.cullBackFaces && !facesViewer) continue;
    if (!facesViewer) n = -n;  // two-sided lighting: an open surface seen from behind is lit too
    double lambert = std::max(0.0, n.dot(light));
    double shade = options.ambient + (1 - options.ambient) * lambert;
    Rgb colour = base;
    if (coloured) {
      double v = options.triangleValues[static_cast<std::size_t>(t)];
      colour =
          std::isfinite(v) ? viridis((v - vmin) / (vmax - vmin)) : Rgb{1, 0, 1};  // magenta: invalid value
    }
    Rgb lit{colour.r * shade, colour.g * shade, colour.b * shade};
    std::string fill = css(lit);
    out += "    <polygon id=\"t" + std::to_string(t) + "\" points=\"" + px(screenX(a)) + "," +
           px(screenY(a)) + " " + px(screenX(b)) + "," + px(screenY(b)) + " " + px(screenX(c)) + "," +
           px(screenY(c)) + "\" fill=\"" + fill + "\" stroke=\"" +
           (options.drawEdges ? css(Rgb{lit.r * 0.7, lit.g * 0.7, lit.b * 0.7}) : fill) +
           "\" stroke-width=\"" + (options.drawEdges ? "0.4" : "0.3") + "\"/>\n";
  }
  out += "  </g>\n";

  out += "  <g id=\"polylines\" fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const auto& line : polylines) {
    if (line.points.size() < 2) continue;
    parseHex(line.colour);
    out += "    <polyline points=\"";
    for (std::size_t i = 0; i < line.points.size(); ++i)
      out += (i ? " " : "") + px(screenX(line.points[i])) + "," + px(screenY(line.points[i]));
    out += "\" stroke=\"" + line.colour + "\" stroke-width=\"" + px(line.widthPx) + "\"/>\n";
  }
  out += "  </g>\n";

  // Legend: polyline labels and the colour bar, in the right band.
  double legendX = W - right + 12, legendY = top + 4;
  for (const auto& line : polylines) {
    if (line.label.empty()) continue;
    out += "  <line x1=\"" + px(legendX) + "\" y1=\"" + px(legendY + 6) + "\" x2=\"" + px(legendX + 18) +
           "\" y2=\"" + px(legendY + 6) + "\" stroke=\"" + line.colour + "\" stroke-width=\"" +
           px(line.widthPx) + "\"/>\n";
    out += "  <text x=\"" + px(legendX + 24) + "\" y=\"" + px(legendY + 10) +
           "\" font-family=\"sans-serif\" font-size=\"12\">" + xmlEscape(line.label) + "</text>\n";
    legendY += 20;
  }
  if (coloured) {
    // The colour label, wrapped at spaces to the legend band (it can be a list of tags).
    const std::size_t perLine = std::max<std::size_t>(8, static_cast<std::size_t>((right - 20) / 7.0));
    std::vector<std::string> labelLines{""};
    std::istringstream words(options.colourLabel);
    for (std::string word; words >> word;) {
      if (!labelLines.back().empty() && labelLines.back().size() + 1 + word.size() > perLine)
        labelLines.emplace_back();
      labelLines.back() += (labelLines.back().empty() ? "" : " ") + word;
    }
    double barTop = legendY + 24 + 15.0 * double(labelLines.size() - 1),
           barHeight = std::min(200.0, H - bottom - barTop - 20);
    out += "  <defs><linearGradient id=\"colourmap\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
    for (int i = 0; i <= 10; ++i)
      out += "<stop offset=\"" + px(i / 10.0) + "\" stop-color=\"" + css(viridis(i / 10.0)) + "\"/>";
    out += "</linearGradient></defs>\n";
    for (std::size_t k = 0; k < labelLines.size(); ++k)
      out += "  <text x=\"" + px(legendX) + "\" y=\"" +
             px(barTop - 8 - 15.0 * double(labelLines.size() - 1 - k)) +
             "\" font-family=\"sans-serif\" font-size=\"12\">" + xmlEscape(labelLines[k]) + "</text>\n";
    out += "  <rect id=\"colourbar\" x=\"" + px(legendX) + "\" y=\"" + px(barTop) +
           "\" width=\"16\" height=\"" + px(barHeight) +
           "\" fill=\"url(#colourmap)\" stroke=\"#000000\" stroke-width=\"0.5\"/>\n";
    out += "  <text x=\"" + px(legendX + 22) + "\" y=\"" + px(barTop + 10) +
           "\" font-family=\"sans-serif\" font-size=\"11\">" + shortNumber(vmax) + "</text>\n";
    out += "  <text x=\"" + px(legendX + 22) + "\" y=\"" + px(barTop + barHeight) +
           "\" font-family=\"sans-serif\" font-size=\"11\">" + shortNumber(vmin) + "</text>\n";
  }

  // Scale bar, bottom left.
  double barMetres = niceScaleBarLength(drawW / scale);
  double barPx = barMetres * scale, y = H - 22;
  char label[32];
  std::snprintf(label, sizeof label, "%g mm", barMetres * 1000);
  out += "  <g id=\"scalebar\" stroke=\"#000000\" stroke-width=\"2\">\n";
  out += "    <line x1=\"" + px(left) + "\" y1=\"" + px(y) + "\" x2=\"" + px(left + barPx) + "\" y2=\"" +
         px(y) + "\"/>\n";
  out += "    <line x1=\"" + px(left) + "\" y1=\"" + px(y - 5) + "\" x2=\"" + px(left) + "\" y2=\"" +
         px(y + 5) + "\"/>\n";
  out += "    <line x1=\"" + px(left + barPx) + "\" y1=\"" + px(y - 5) + "\" x2=\"" + px(left + barPx) +
         "\" y2=\"" + px(y + 5) + "\"/>\n";
  out += "  </g>\n";
  out += "  <text id=\"scalelabel\" x=\"" + px(left + barPx + 8) + "\" y=\"" + px(y + 4) +
         "\" font-family=\"sans-serif\" font-size=\"12\">" + label + "</text>\n";
  out += "  <text x=\"" + px(W - 8) + "\" y=\"" + px(H - 8) +
         "\" font-family=\"sans-serif\" font-size=\"10\" "
         "fill=\"#666666\" text-anchor=\"end\">" +
         xmlEscape(view.name) + " view</text>\n";
  out += "</svg>\n";
  return out;
}

}  // namespace sutura
