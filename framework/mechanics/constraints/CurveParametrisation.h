#pragma once
// Arc-length parametrisation of an open curve (a chain of mesh nodes), measured from
// the chain end nearest to a given start point (the paper's §6.1: arc length from A).
#include <string>
#include <vector>

#include "framework/base/Types.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura::constraints {

struct CurveParametrisation {
  std::vector<int> nodes;   // ordered from the start end
  std::vector<double> arc;  // m: cumulative arc length at each node, arc[0] = 0
  double length() const { return arc.empty() ? 0.0 : arc.back(); }
  // Relative arc length of node i in [0, 1].
  double relative(size_t i) const { return arc[i] / length(); }
  // The point at arc length s (clamped to [0, length]) as edge i (nodes[i], nodes[i+1])
  // and the weight t of nodes[i+1] (point = (1-t) P_i + t P_{i+1}). Zero-length edges are
  // never returned.
  void locate(double s, int& edge, double& t) const;
};

// `chain`: node indices in chain order (open, at least 2 nodes); `start`: a position;
// the chain end nearer to it becomes the start (ties: the first node of `chain`).
// Throws MeshError (naming `curveName`) when the chain is too short, repeats a node or
// has zero length.
CurveParametrisation parametriseChain(const std::vector<int>& chain, const Eigen::Matrix3Xd& points,
                                      const Vec3& start, const std::string& curveName);

// Same for a curve region of the mesh (its edges in any order; must form one open chain).
CurveParametrisation parametriseCurve(const TetMesh& mesh, const std::string& region, const Vec3& start);

}  // namespace sutura::constraints
