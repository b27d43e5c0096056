#pragma once
// Point location in a tetrahedral mesh: the tetrahedron that holds a point, with the point's
// barycentric coordinates in it. The tetrahedra are bucketed by their bounding boxes on a
// uniform grid of about one cell per tetrahedron (two counting passes), so a query looks at
// the few tetrahedra of one cell. A point outside the mesh (a finer mesh's boundary node
// just outside a coarser mesh of the same body) gets the nearby tetrahedron it is least
// outside of, searched in growing rings of cells, and coordinates that extrapolate
// linearly from it.
#include <array>
#include <vector>

#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

struct TetLocation {
  int tet = -1;                     // -1: the mesh has no tetrahedra
  std::array<double, 4> weights{};  // barycentric coordinates (sum 1; all >= 0 inside)
  double outside = 0;               // -min(weights): <= 0 inside the tetrahedron
};

class TetLocator {
 public:
  // `points` (3 x N) are the positions to locate in: the mesh's own rest points, or a
  // deformed configuration of it (every tetrahedron positively oriented).
  TetLocator(const TetMesh& mesh, const Eigen::Matrix3Xd& points);
  explicit TetLocator(const TetMesh& mesh) : TetLocator(mesh, mesh.points) {}

  TetLocation locate(const Eigen::Vector3d& p) const;
  // Cells of the grid: at most about 4 per tetrahedron, whatever the mesh's shape.
  int cellCount() const { return dims_[0] * dims_[1] * dims_[2]; }

 private:
  TetLocation weightsIn(int tet, const Eigen::Vector3d& p) const;
  std::array<int, 3> cellOf(const Eigen::Vector3d& p) const;
  int cellIndex(int i, int j, int k) const { return (k * dims_[1] + j) * dims_[0] + i; }

  const TetMesh& mesh_;
  std::vector<Eigen::Matrix3d> inverseEdges_;  // per tetrahedron: [x1-x0, x2-x0, x3-x0]^-1
  std::vector<Eigen::Vector3d> origins_;       // per tetrahedron: x0
  Eigen::Vector3d lower_ = Eigen::Vector3d::Zero();
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> start_;  // cell c's tetrahedra: tets_[start_[c] .. start_[c + 1])
  std::vector<int> tets_;
};

}  // namespace sutura::mesh
