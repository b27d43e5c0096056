#include "framework/mechanics/TetMesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "framework/base/ClosestWords.h"
#include "framework/base/Error.h"
#include "framework/mechanics/mesh/MeshValidation.h"
#include "framework/mechanics/mesh/SurfaceExtraction.h"

namespace sutura {

double deformedVolume(const TetMesh& rest, const Vector& x) {
  double volume = 0;
  for (const auto& t : rest.tets) {
    Mat3 d;
    for (int k = 0; k < 3; ++k) d.col(k) = nodeOf(x, t[k + 1]) - nodeOf(x, t[0]);
    volume += d.determinant() / 6.0;
  }
  return volume;
}

RegionKind regionKindOfDimension(int dimension) {
  static const RegionKind kinds[] = {RegionKind::Points, RegionKind::Curve, RegionKind::Surface,
                                     RegionKind::Volume};
  return kinds[dimension];
}

const char* regionKindName(RegionKind kind) {
  switch (kind) {
    case RegionKind::Volume:
      return "volume";
    case RegionKind::Surface:
      return "surface";
    case RegionKind::Curve:
      return "curve";
    case RegionKind::Points:
      return "points";
  }
  return "unknown";
}

Vector TetMesh::positions() const {
  Vector x(3 * nodeCount());
  for (int n = 0; n < nodeCount(); ++n) x.segment<3>(3 * n) = points.col(n);
  return x;
}

const Region& TetMesh::region(const std::string& name) const {
  auto it = regions.find(name);
  if (it != regions.end()) return it->second;
  std::string known;
  for (const auto& [n, r] : regions)
    known += (known.empty() ? "" : ", ") + n + " (" + regionKindName(r.kind) + ")";
  throw MeshError("no region named '" + name + "' in mesh" + (source.empty() ? std::string() : " " + source) +
                  "; known regions: " + (known.empty() ? std::string("none") : known));
}

void TetMesh::addRegion(Region r) {
  if (r.nodes.empty()) {
    for (int t : r.tets)
      if (t >= 0 && t < tetCount()) r.nodes.insert(r.nodes.end(), tets[t].begin(), tets[t].end());
    for (const auto& tri : r.triangles) r.nodes.insert(r.nodes.end(), tri.begin(), tri.end());
    for (const auto& e : r.edges) r.nodes.insert(r.nodes.end(), e.begin(), e.end());
  }
  std::sort(r.nodes.begin(), r.nodes.end());
  r.nodes.erase(std::unique(r.nodes.begin(), r.nodes.end()), r.nodes.end());
  std::string name = r.name;
  regions[name] = std::move(r);
}

std::vector<std::array<int, 3>> TetMesh::boundaryTriangles() const { return mesh::boundaryOfMesh(*this); }

double TetMesh::tetVolume(int t) const {
  const auto& v = tets[t];
  const Vec3 p0 = points.col(v[0]);
  Mat3 D;
  D.col(0) = points.col(v[1]) - p0;
  D.col(1) = points.col(v[2]) - p0;
  D.col(2) = points.col(v[3]) - p0;
  return D.determinant() / 6.0;
}

double TetMesh::totalVolume() const {
  double sum = 0;
  for (int t = 0; t < tetCount(); ++t) sum += tetVolume(t);
  return sum;
}

MeshQuality TetMesh::quality() const {
  MeshQuality q;
  q.tetCount = tetCount();
  if (tets.empty()) return q;
  q.minDihedralDegrees = std::numeric_limits<double>::infinity();
  q.maxDihedralDegrees = -std::numeric_limits<double>::infinity();
  q.minVolume = std::numeric_limits<double>::infinity();
  q.maxAspectRatio = -std::numeric_limits<double>::infinity();
  // Face k is opposite vertex k; outward for a positive tetrahedron.
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (int t = 0; t < tetCount(); ++t) {
    const auto& v = tets[t];
    Vec3 p[4];
    for (int i = 0; i < 4; ++i) p[i] = points.col(v[i]);
    const double vol = tetVolume(t);
    if (vol < q.minVolume) {
      q.minVolume = vol;
      q.minVolumeTet = t;
    }
    Vec3 n[4];
    double area = 0;
    for (int k = 0; k < 4; ++k) {
      n[k] = (p[kFace[k][1]] - p[kFace[k][0]]).cross(p[kFace[k][2]] - p[kFace[k][0]]);
      area += 0.5 * n[k].norm();
    }
    // Dihedral angle between two faces = pi - angle between their outward normals.
    for (int k = 0; k < 4; ++k)
      for (int l = k + 1; l < 4; ++l) {
        const double nn = n[k].norm() * n[l].norm();
        double c = nn > 0 ? n[k].dot(n[l]) / nn : 1.0;
        c = std::clamp(c, -1.0, 1.0);
        const double angle = 180.0 - std::acos(c) * 180.0 / std::numbers::pi;
        if (angle < q.minDihedralDegrees) {
          q.minDihedralDegrees = angle;
          q.minDihedralTet = t;
        }
        if (angle > q.maxDihedralDegrees) {
          q.maxDihedralDegrees = angle;
          q.maxDihedralTet = t;
        }
      }
    // Circumradius R = |a²(b×c) + b²(c×a) + c²(a×b)| / (12 V), inradius r = 3 V / area.
    const Vec3 a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
    const double numerator =
        (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b)).norm();
    double ratio = std::numeric_limits<double>::infinity();
    if (vol > 0 && area > 0) {
      const double R = numerator / (12.0 * vol), r = 3.0 * vol / area;
      ratio = R / (3.0 * r);
    }
    if (ratio > q.maxAspectRatio) {
      q.maxAspectRatio = ratio;
      q.worstAspectTet = t;
    }
  }
  return q;
}

std::string TetMesh::describeTet(int t) const {
  std::string s = "tetrahedron " + std::to_string(t);
  if (t >= 0 && t < static_cast<int>(elementIds.size()))
    s = "element " + std::to_string(elementIds[t]) + " (" + s + ")";
  if (!source.empty()) s += " of " + source;
  return s;
}

void TetMesh::validate() const {
  for (int n = 0; n < nodeCount(); ++n)
    if (!points.col(n).allFinite())
      throw MeshError("node " + std::to_string(n) + " has a non-finite coordinate" +
                      (source.empty() ? std::string() : " in " + source));
  for (int t = 0; t < tetCount(); ++t)
    if (auto problem = mesh::tetDefect(*this, t)) throw MeshError(describeTet(t) + ": " + *problem);
  for (const auto& entry : regions) {
    const std::string& name = entry.first;  // (a named variable: lambdas cannot capture bindings in clang 14)
    const Region& r = entry.second;
    auto bad = [&](const std::string& what) {
      throw MeshError("region '" + name + "' refers to " + what +
                      (source.empty() ? std::string() : " in " + source));
    };
    for (int t : r.tets)
      if (t < 0 || t >= tetCount())
        bad("tetrahedron " + std::to_string(t) + ", out of range [0, " + std::to_string(tetCount()) + ")");
    auto checkNode = [&](int n) {
      if (n < 0 || n >= nodeCount())
        bad("node " + std::to_string(n) + ", out of range [0, " + std::to_string(nodeCount()) + ")");
    };
    for (const auto& tri : r.triangles)
      for (int n : tri) checkNode(n);
    for (const auto& e : r.edges)
      for (int n : e) checkNode(n);
    for (int n : r.nodes) checkNode(n);
  }
}

std::string unknownRegionText(const TetMesh& mesh, const std::string& name) {
  std::vector<std::string> names;
  for (const auto& [n, r] : mesh.regions) names.push_back(n);
  if (names.empty()) return "no region '" + name + "': the mesh has no named regions";
  const std::string close = didYouMean(name, names);
  if (!close.empty()) return "no region '" + name + "' in the mesh" + close;
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  return "no region '" + name + "' in the mesh; its regions: " + all;
}

std::string describeMesh(const TetMesh& mesh, const MeshQuality& q) {
  std::ostringstream s;
  s.precision(4);
  // The file is named once, not in every element's description.
  auto tet = [&](int t) {
    std::string d = mesh.describeTet(t);
    const std::string of = " of " + mesh.source;
    if (!mesh.source.empty())
      for (auto at = d.find(of); at != std::string::npos; at = d.find(of)) d.erase(at, of.size());
    return d;
  };
  s << "mesh" << (mesh.source.empty() ? std::string() : " " + mesh.source) << ": " << mesh.nodeCount()
    << " nodes, " << mesh.tetCount() << " tetrahedra, volume " << mesh.totalVolume() * 1e6 << " mL";
  if (q.tetCount > 0)
    s << "; quality: dihedral angles " << q.minDihedralDegrees << " to " << q.maxDihedralDegrees << " deg ("
      << tet(q.minDihedralTet) << ", " << tet(q.maxDihedralTet) << "), min volume " << q.minVolume * 1e9
      << " mm^3 (" << tet(q.minVolumeTet) << "), worst aspect ratio " << q.maxAspectRatio << " ("
      << tet(q.worstAspectTet) << ")";
  // A few regions in full; many by name only (`sutura check SCENE` prints them all).
  constexpr std::size_t kDetailedRegions = 6;
  if (mesh.regions.size() > kDetailedRegions) {
    s << "; " << mesh.regions.size() << " regions:";
    bool firstName = true;
    for (const auto& [name, r] : mesh.regions) {
      s << (firstName ? " " : ", ") << name;
      firstName = false;
    }
    s << " (sutura check lists their sizes)";
    return s.str();
  }
  s << "; regions:";
  if (mesh.regions.empty()) s << " none";
  bool first = true;
  for (const auto& [name, r] : mesh.regions) {
    s << (first ? " " : ", ") << name << " (" << regionKindName(r.kind);
    if (r.kind == RegionKind::Volume) s << ", " << r.tets.size() << " tetrahedra";
    if (r.kind == RegionKind::Surface) s << ", " << r.triangles.size() << " triangles";
    if (r.kind == RegionKind::Curve) s << ", " << r.edges.size() << " edges";
    s << ", " << r.nodes.size() << " nodes)";
    first = false;
  }
  return s.str();
}

}  // namespace sutura
