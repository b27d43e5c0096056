#include "framework/mechanics/mesh/RegionChecks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include "framework/base/Error.h"
#include "framework/mechanics/mesh/CurveChains.h"
#include "framework/mechanics/mesh/NodeTets.h"
#include "framework/mechanics/mesh/SurfaceExtraction.h"

namespace sutura::mesh {
namespace {

Triangle sorted(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}
Edge sorted(Edge e) {
  if (e[0] > e[1]) std::swap(e[0], e[1]);
  return e;
}

InteriorFaces interiorFacesWith(const TetMesh& mesh, const Region& surface, const NodeTets& use) {
  InteriorFaces r;
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) {
    const Triangle& tri = surface.triangles[i];
    const int n = use.faceUse(tri);
    if (n == 1) continue;
    ++r.count;
    r.inside += n >= 2;
    if (r.first < 0) {
      r.first = static_cast<int>(i);
      for (int a : tri)
        if (a >= 0 && a < mesh.nodeCount()) r.firstCentroid += mesh.points.col(a) / 3.0;
    }
  }
  return r;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string point(const Vec3& x) { return "(" + num(x[0]) + ", " + num(x[1]) + ", " + num(x[2]) + ") m"; }

double diagonal(const TetMesh& mesh) {
  if (mesh.nodeCount() == 0) return 0;
  return (mesh.points.rowwise().maxCoeff() - mesh.points.rowwise().minCoeff()).norm();
}

bool validNodes(const TetMesh& mesh, const Region& r) {
  for (int n : r.nodes)
    if (n < 0 || n >= mesh.nodeCount()) return false;
  return true;
}

int elementCount(const Region& r) {
  switch (r.kind) {
    case RegionKind::Volume:
      return static_cast<int>(r.tets.size());
    case RegionKind::Surface:
      return static_cast<int>(r.triangles.size());
    case RegionKind::Curve:
      return static_cast<int>(r.edges.size());
    case RegionKind::Points:
      return static_cast<int>(r.nodes.size());
  }
  return 0;
}

}  // namespace

InteriorFaces interiorFaces(const TetMesh& mesh, const Region& surface) {
  return interiorFacesWith(mesh, surface, NodeTets(mesh));
}

void requireBoundarySurface(const TetMesh& mesh, const std::string& name, const std::string& component,
                            const std::string& field, const std::string& allowField) {
  auto it = mesh.regions.find(name);
  if (it == mesh.regions.end() || it->second.kind != RegionKind::Surface) return;
  const Region& r = it->second;
  const InteriorFaces f = interiorFaces(mesh, r);
  if (f.count == 0) return;
  const Triangle& t = r.triangles[f.first];
  std::string what = f.inside == f.count ? "inside the body (faces of two tetrahedra)"
                     : f.inside == 0     ? "that are faces of no tetrahedron"
                                         : "inside the body or faces of no tetrahedron";
  throw InputError("surface region '" + name + "' has " + std::to_string(f.count) + " of its " +
                       std::to_string(r.triangles.size()) + " triangles " + what +
                       ", not on the boundary of the volume mesh; the first is triangle " +
                       std::to_string(f.first) + " (nodes " + std::to_string(t[0]) + ", " +
                       std::to_string(t[1]) + ", " + std::to_string(t[2]) + ") at " + point(f.firstCentroid) +
                       ". Fix the mesh's region (e.g. Gmsh: classify over CombinedBoundary, not Boundary, "
                       "of several volumes), or set " +
                       allowField + "=\"true\" where the scene means faces inside the body",
                   {}, component, field);
}

DuplicateNodes duplicateNodes(const TetMesh& mesh, double relativeTolerance) {
  DuplicateNodes d;
  const double tol = relativeTolerance * diagonal(mesh);
  const int n = mesh.nodeCount();
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::make_tuple(mesh.points(0, a), mesh.points(1, a), mesh.points(2, a), a) <
           std::make_tuple(mesh.points(0, b), mesh.points(1, b), mesh.points(2, b), b);
  });
  std::vector<char> dup(n, 0);
  for (int i = 0; i < n; ++i) {
    const int a = order[i];
    for (int j = i + 1; j < n; ++j) {
      const int b = order[j];
      if (mesh.points(0, b) - mesh.points(0, a) > tol) break;
      if ((mesh.points.col(b) - mesh.points.col(a)).norm() <= tol && !dup[b]) {
        dup[b] = 1;
        ++d.count;
        if (d.firstA < 0 || std::min(a, b) < d.firstA) {
          d.firstA = std::min(a, b);
          d.firstB = std::max(a, b);
        }
      }
    }
  }
  return d;
}

CurveShape curveShape(const TetMesh& mesh, const Region& curve) {
  CurveShape s;
  if (auto chains = orderIntoChains(curve.edges)) {
    s.chains = static_cast<int>(chains->size());
    for (const auto& c : *chains) s.closedChains += c.closed;
  } else {
    s.simple = false;
  }
  if (curve.edges.empty()) return s;
  for (const auto& [name, r] : mesh.regions) {
    if (r.kind != RegionKind::Surface || r.triangles.empty()) continue;
    std::set<Edge> edges;
    for (const auto& t : r.triangles)
      for (int k = 0; k < 3; ++k) edges.insert(sorted(Edge{t[k], t[(k + 1) % 3]}));
    bool all = true;
    for (const auto& e : curve.edges) all = all && edges.count(sorted(e));
    if (all) s.onSurfaces.push_back(name);
  }
  return s;
}

double largestPlaneDistance(const TetMesh& mesh, const Region& region, const Vec3& unitNormal,
                            double offset) {
  double d = 0;
  for (int n : region.nodes)
    if (n >= 0 && n < mesh.nodeCount())
      d = std::max(d, std::abs(unitNormal.dot(mesh.points.col(n)) - offset));
  return d;
}

std::vector<std::string> describeRegions(const TetMesh& mesh) {
  std::vector<std::string> lines;
  const NodeTets use(mesh);
  std::set<Triangle> named;
  for (const auto& [name, r] : mesh.regions) {
    std::string line = name + ": " + regionKindName(r.kind) + ", ";
    const int count = elementCount(r);
    if (!validNodes(mesh, r)) {
      lines.push_back("warning: " + line + "refers to nodes outside the mesh");
      continue;
    }
    switch (r.kind) {
      case RegionKind::Volume: {
        double v = 0;
        for (int t : r.tets)
          if (t >= 0 && t < mesh.tetCount()) v += mesh.tetVolume(t);
        line += std::to_string(count) + " tetrahedra, volume " + num(v) + " m^3";
        break;
      }
      case RegionKind::Surface: {
        const InteriorFaces f = interiorFacesWith(mesh, r, use);
        line += std::to_string(count) + " triangles, area " + num(surfaceArea(mesh, r.triangles)) + " m^2, " +
                std::to_string(count - f.count) + " on the boundary";
        if (r.flippedTriangles > 0)
          line += " (" + std::to_string(r.flippedTriangles) + " listed facing inward, turned outward)";
        for (const auto& t : r.triangles) named.insert(sorted(t));
        if (f.count > 0) {
          line = "warning: " + line + ", " + std::to_string(f.count) +
                 (f.inside == f.count ? " inside the body" : " not on the boundary") + " (first at " +
                 point(f.firstCentroid) + ")";
        }
        break;
      }
      case RegionKind::Curve: {
        const CurveShape c = curveShape(mesh, r);
        line += std::to_string(count) + " edges, length " + num(curveLength(mesh, r.edges)) + " m, ";
        if (!c.simple)
          line += "not a chain (a node with three or more edges, or a repeated edge)";
        else
          line += std::to_string(c.chains) + (c.chains == 1 ? " chain" : " chains") +
                  (c.closedChains ? " (" + std::to_string(c.closedChains) + " closed)" : std::string());
        if (c.onSurfaces.empty()) {
          line += ", on no surface region";
        } else {
          line += ", on";
          for (const auto& s : c.onSurfaces) line += " " + s;
        }
        if (!c.simple || c.chains > 1) line = "warning: " + line;
        break;
      }
      case RegionKind::Points:
        line += std::to_string(count) + (count == 1 ? " node" : " nodes");
        break;
    }
    if (count == 0) line = "warning: " + name + ": " + regionKindName(r.kind) + ", names no element";
    lines.push_back(line);
  }
  const DuplicateNodes d = duplicateNodes(mesh);
  if (d.count > 0)
    lines.push_back("warning: " + std::to_string(d.count) +
                    " nodes at the same position as another node (first: " + std::to_string(d.firstA) +
                    " and " + std::to_string(d.firstB) + " at " + point(mesh.points.col(d.firstA)) +
                    "): the mesh is split there");
  int boundary = 0, unnamed = 0;
  double unnamedArea = 0;
  for (const auto& t : boundaryOfMesh(mesh)) {
    ++boundary;
    if (!named.count(sorted(t))) {
      ++unnamed;
      unnamedArea += areaVector(mesh, t).norm();
    }
  }
  if (boundary > 0)
    lines.push_back(unnamed == 0
                        ? "boundary: " + std::to_string(boundary) +
                              " triangles, every one in a named surface region"
                        : "boundary: " + std::to_string(boundary) + " triangles, " + std::to_string(unnamed) +
                              " in no named surface region (area " + num(unnamedArea) + " m^2; free there)");
  return lines;
}

std::vector<std::string> regionWarnings(const TetMesh& mesh) {
  std::vector<std::string> out;
  for (const auto& [name, r] : mesh.regions) {
    if (elementCount(r) == 0) out.push_back("region '" + name + "' names no element");
    if (r.kind == RegionKind::Curve && !r.edges.empty()) {
      const CurveShape c = curveShape(mesh, r);
      if (!c.simple)
        out.push_back("curve region '" + name + "' is not a chain (a node with three or more edges)");
      else if (c.chains > 1)
        out.push_back("curve region '" + name + "' has " + std::to_string(c.chains) +
                      " separate pieces, not one chain");
    }
  }
  const DuplicateNodes d = duplicateNodes(mesh);
  if (d.count > 0)
    out.push_back(std::to_string(d.count) + " nodes lie at the same position as another node (first: nodes " +
                  std::to_string(d.firstA) + " and " + std::to_string(d.firstB) + " at " +
                  point(mesh.points.col(d.firstA)) +
                  "): surfaces and the body are split there (merge coincident nodes when meshing)");
  return out;
}

}  // namespace sutura::mesh
