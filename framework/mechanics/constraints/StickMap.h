#pragma once
// The paper's stick condition (§5.1): each slave node keeps its barycentric position in
// the master triangle (or edge) that holds it in a given configuration:
//   f_n = λi f_i + λj f_j + λk f_k,  with  λi P_i + λj P_j + λk P_k = the point of the
//   master surface nearest to P_n.
// A node exactly on the master surface gets the barycentric coordinates of itself; a node
// just outside every element (a mesh boundary, round-off) takes the nearest element and
// the nearest point of it (weights clamped to the element). `distance` says how far off
// the node was. Slave nodes that are themselves master nodes get no entry (they are where
// they are). Weights below 1e-12 are dropped (a node on an edge follows the edge only).
#include <array>
#include <vector>

#include "framework/base/Types.h"
#include "framework/mechanics/constraints/FollowPoint.h"

namespace sutura::constraints {

std::vector<FollowPoint> stickToTriangles(const std::vector<int>& slaveNodes,
                                          const std::vector<std::array<int, 3>>& masterTriangles,
                                          const Eigen::Matrix3Xd& points);
std::vector<FollowPoint> stickToEdges(const std::vector<int>& slaveNodes,
                                      const std::vector<std::array<int, 2>>& masterEdges,
                                      const Eigen::Matrix3Xd& points);

// Closest point of triangle (a, b, c) to p, as barycentric weights (sum 1, each >= 0).
std::array<double, 3> closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
// Closest point of segment (a, b) to p: the weight t of b (point = (1 - t) a + t b).
double closestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace sutura::constraints
