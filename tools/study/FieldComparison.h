#pragma once
// Comparing nodal fields of two meshes of the same body (two refinements, or two mesh
// families): a field given at the nodes of mesh B, linear in each of its tetrahedra, is
// evaluated at points (for example the nodes of mesh A) and compared with A's own field
// there. Points are located with a uniform grid of B's tetrahedra. A point outside B (a
// node of A on the curved skin lies outside B's flat facets by up to the chord's sagitta)
// takes the tetrahedron it is least outside of, with its barycentric weights either
// clamped to the tetrahedron (the value at the nearest point of it) or extrapolated
// linearly (exact for a linear field).
#include <vector>

#include "framework/mechanics/TetMesh.h"

namespace sutura::study {

enum class Outside { Clamp, Extrapolate };

// Finds the tetrahedron of `mesh` holding a point. The mesh must outlive the locator.
class TetLocator {
 public:
  explicit TetLocator(const TetMesh& mesh);
  struct Hit {
    int tet = -1;               // -1: the mesh has no tetrahedra
    Eigen::Vector4d weights{};  // barycentric, sum 1 (clamped or extrapolated when outside)
    bool inside = false;        // within round-off of the tetrahedron
    double outsideBy = 0;       // m: distance from the point to the weights' point when clamped; else 0
  };
  Hit locate(const Vec3& p, Outside outside = Outside::Clamp) const;

 private:
  const TetMesh& mesh_;
  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1;
  Eigen::Vector3i cells_ = Eigen::Vector3i::Ones();
  std::vector<std::vector<int>> buckets_;
  Eigen::Vector3i cellOf(const Vec3& p) const;
  Eigen::Vector4d barycentric(int tet, const Vec3& p) const;
};

// The field (3 values per node of `mesh`, node-major) at each point (columns of `points`).
Vector interpolateField(const TetMesh& mesh, const Vector& field, const Eigen::Matrix3Xd& points,
                        Outside outside = Outside::Clamp);

struct FieldDifference {
  int points = 0;                  // compared points
  int outsidePoints = 0;           // points outside the interpolated mesh (beyond 1e-9 relative)
  double maxOutsideBy = 0;         // m: the farthest of them (clamped distance)
  double maxDifference = 0;        // max over the points of |u_A - u_B(X)|, m
  double rmsDifference = 0;        // root mean square of the same, m
  double rmsMagnitude = 0;         // root mean square of |u_B(X)| over the points, m (a scale)
  double maxMagnitude = 0;         // max of |u_B(X)| over the points, m
  double maxFineMagnitude = 0;     // max |u_B| over the nodes of B, m (the scale of older reports)
  Vec3 worstPoint = Vec3::Zero();  // where maxDifference is
};

// A's field at A's nodes against B's field interpolated there (A "coarse", B "fine" in a
// refinement study; any two meshes of the same body otherwise).
FieldDifference compareFields(const TetMesh& a, const Vector& fieldA, const TetMesh& b, const Vector& fieldB,
                              Outside outside = Outside::Clamp);

// Both fields interpolated at the same points (for example the nodes of a third mesh, or
// a regular grid inside the body); rms/max magnitudes are those of field B.
FieldDifference compareFieldsAt(const Eigen::Matrix3Xd& points, const TetMesh& a, const Vector& fieldA,
                                const TetMesh& b, const Vector& fieldB, Outside outside = Outside::Clamp);

}  // namespace sutura::study
