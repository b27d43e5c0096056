#include "components/exporters/SvgViewExporter.h"

#include <algorithm>

#include "components/exporters/ExporterSupport.h"
#include "components/exporters/GeometricProbes.h"
#include "framework/io/SvgViewRenderer.h"
#include "framework/mechanics/mesh/CurveChains.h"
#include "framework/stage/StageNaming.h"

#include "framework/base/Progress.h"

namespace sutura {
namespace {

// Distinct line colours for the curves, dark enough on the skin colour.
const char* curveColour(std::size_t i) {
  static const char* palette[] = {"#c0142a", "#1f4fb4", "#12803c", "#8a2be2",
                                  "#d2691e", "#008b8b", "#444444"};
  return palette[i % (sizeof palette / sizeof palette[0])];
}

// A curve as polylines: one per chain when it forms chains, else one segment per edge.
std::vector<std::vector<int>> curvePieces(const Region& curve) {
  std::vector<std::vector<int>> pieces;
  if (auto chains = mesh::orderIntoChains(curve.edges)) {
    for (const auto& c : *chains) {
      std::vector<int> nodes = c.nodes;
      if (c.closed && !nodes.empty()) nodes.push_back(nodes.front());
      pieces.push_back(std::move(nodes));
    }
  } else {
    for (const auto& e : curve.edges) pieces.push_back({e[0], e[1]});
  }
  return pieces;
}

}  // namespace

void SvgViewExporter::init() {
  for (const std::string& v : views())
    if (v != "frontal" && v != "lateral") fail(views, "unknown view '" + v + "' (allowed: frontal, lateral)");
  if (views().size() > 1 && file().find("{view}") == std::string::npos)
    fail(file, "several views are drawn, so the file name needs {view} (e.g. {stage}_{view}.svg)");
  requireEarlierState(*this, stateLink, kExporterAfterState);
  if (const TetMesh* mesh = meshAtInit(stateLink.get()))
    for (const std::string& name : curves()) requireRegion(*this, *mesh, curves, name, RegionKind::Curve);
}

void SvgViewExporter::run(RunContext& context) {
  const MechanicalState& s = solvedState(*this, stateLink);
  const TetMesh& rest = s.mesh();
  const Vector& x = s.positions();
  const Eigen::Matrix3Xd solved = Eigen::Map<const Eigen::Matrix3Xd>(x.data(), 3, rest.nodeCount());
  const std::vector<std::array<int, 3>> surface = rest.boundaryTriangles();

  std::vector<std::string> names = curves();
  if (names.empty())
    for (const auto& [name, region] : rest.regions)
      if (region.kind == RegionKind::Curve) names.push_back(name);
  std::vector<SvgPolyline> lines;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Region& region = requireRegion(*this, rest, curves, names[i], RegionKind::Curve);
    bool first = true;
    for (const auto& piece : curvePieces(region)) {
      SvgPolyline line;
      for (int n : piece) line.points.push_back(solved.col(n));
      line.colour = curveColour(i);
      if (first) line.label = names[i];
      first = false;
      lines.push_back(std::move(line));
    }
  }

  SvgRenderOptions options;
  options.widthPx = width();
  options.heightPx = height();
  options.pixelsPerMetre = pixelsPerMetre();
  const std::string upstream = upstreamWarning(s);
  if (!s.converged())
    options.warning = "NOT CONVERGED" +
                      (s.results().solve.message.empty() ? std::string() : ": " + s.results().solve.message) +
                      (upstream.empty() ? std::string() : "; it " + upstream);
  else if (!upstream.empty())
    options.warning = "UNCONVERGED START: this stage " + upstream;
  if (colourBy() == SvgColouring::Stretch) {
    options.triangleValues = triangleMaxStretches(rest, x, surface);
    options.colourLabel = "skin stretch";
  }
  const std::string stem = stageFileStem(s);
  for (const std::string& v : views()) {
    const SvgView view = v == "lateral" ? SvgView::lateral() : SvgView::frontal();
    options.title = title().empty() ? stageName(s) + " - " + v + " view" : title() + " (" + v + ")";
    const std::string svg = renderSvgView(solved, surface, view, lines, options);
    std::string name = expandStagePattern(file(), stem);
    for (std::size_t at = name.find("{view}"); at != std::string::npos; at = name.find("{view}"))
      name.replace(at, 6, v);
    Progress::event(stageName(s), "writing " + name);
    writeTextFile(context.outputFile(name), svg);
    context.recordOutput({stageName(s), "picture", name});
  }
}

SUTURA_REGISTER_COMPONENT(SvgViewExporter, "SvgViewExporter", "exporter",
                          "Draws a solved stage from the front and the side as SVG (shaded surface, suture "
                          "lines, scale bar, NOT CONVERGED when so)");

}  // namespace sutura
