#pragma once
// Ray casting against a triangulated surface: a bounding-volume hierarchy (TriangleTree.h)
// and the Möller-Trumbore ray-triangle test in double precision. A query returns every
// crossing of the ray, not only the nearest, so that a caller can tell a surface that is
// crossed once (star-shaped about the origin) from one crossed several times.
#include <array>
#include <vector>

#include "components/scan/TriangleTree.h"
#include "framework/base/Types.h"

namespace sutura::scan {

class SurfaceRays {
 public:
  struct Hit {
    double t = 0;       // distance along the unit direction
    int triangle = -1;  // index into the triangles
    double cosine = 0;  // direction · unit normal of the triangle (its orientation as stored)
  };

  SurfaceRays(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles);
  // Crossings of origin + t u, t > 0 (u a unit vector), sorted by t; crossings within
  // `merge` of each other (the ray through an edge or a vertex of two triangles) count once.
  std::vector<Hit> hits(const Vec3& origin, const Vec3& u, double merge) const;
  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }

 private:
  std::vector<Vec3> vertices_;
  std::vector<std::array<int, 3>> triangles_;
  TriangleTree tree_;
};

}  // namespace sutura::scan
