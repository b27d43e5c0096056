#pragma once
// Numeric types shared by every mechanics module.
#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace sutura {

using Vector = Eigen::VectorXd;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
// Column-major, int indices: what CHOLMOD, KLU and KINSOL's custom matrices expect.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Triplet = Eigen::Triplet<double, int>;

// Node positions of a whole mesh are one vector, node-major: x[3*n + k], k = x, y, z.
inline Vec3 nodeOf(const Vector& x, int n) { return x.segment<3>(3 * n); }

// The cross-product matrix: skew(v) w = v × w.
inline Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

}  // namespace sutura
