#pragma once
// Signed distance from a point to a triangulated surface: the distance to the NEAREST point
// of the surface, found by a closest-point query on a bounding-volume hierarchy (TriangleTree.h;
// nearer child first, boxes farther than the
// best so far skipped: logarithmic time), and its sign by the angle-weighted pseudo-normal of
// the nearest feature (Bærentzen & Aanæs 2005, IEEE TVCG 11(3)): the face's normal when the
// nearest point is inside a triangle, the sum of the two faces' normals on an edge, the sum of
// the faces' normals weighted by their angles at a vertex. On a closed, consistently oriented
// surface this sign is exact: + on the side the triangles' normals point to, - on the other.
//
// An open surface (a scan, cut off at the chest) has a boundary. Where the nearest point is on
// it (a point beyond the ragged rim), the distance is still the distance to that nearest
// point, and the sign is that of the boundary edge's or vertex's pseudo-normal, made of its
// one or few triangles only: the side of the scan's last triangles as if the scan went on
// past its rim. `onBoundary` says so, for a caller that wants to treat those points apart.
// A point exactly on the surface's tangent plane there counts as + (outside).
#include <array>
#include <vector>

#include "components/scan/TriangleTree.h"
#include "framework/base/Types.h"

namespace sutura::scan {

// The point of triangle (a, b, c) nearest p, as barycentric weights (wa + wb + wc = 1; a weight
// of exactly 0 where the point lies on the opposite edge, two where on a vertex), and its
// squared distance. Real-Time Collision Detection (Ericson 2005) §5.1.5, by Voronoi regions.
struct TrianglePoint {
  Vec3 point;
  std::array<double, 3> weights;
  double squaredDistance;
};
TrianglePoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class SurfaceDistance {
 public:
  enum class Feature { Face, Edge, Vertex };
  struct Nearest {
    double distance = 0;        // >= 0, to the nearest point
    double signedDistance = 0;  // + on the side the triangles' normals point to
    Vec3 point = Vec3::Zero();  // the nearest point of the surface
    int triangle = -1;          // a triangle it lies on
    Feature feature = Feature::Face;
    bool onBoundary = false;  // the nearest feature is on the surface's boundary (an open rim)
  };

  // Triangles consistently oriented (SurfaceTopology's repair makes them so); edges shared by
  // more than two triangles are taken with all of them.
  SurfaceDistance(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles);
  // Needs at least one triangle.
  Nearest nearest(const Vec3& p) const;
  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }

 private:
  void pseudoNormals();

  std::vector<Vec3> vertices_;
  std::vector<std::array<int, 3>> triangles_;
  TriangleTree tree_;
  std::vector<Vec3> faceNormal_;                 // unit (zero for a collapsed triangle)
  std::vector<std::array<Vec3, 3>> edgeNormal_;  // per triangle, edge k = (corner k, corner k+1)
  std::vector<std::array<bool, 3>> edgeOnBoundary_;
  std::vector<Vec3> vertexNormal_;
  std::vector<char> vertexOnBoundary_;
};

}  // namespace sutura::scan
