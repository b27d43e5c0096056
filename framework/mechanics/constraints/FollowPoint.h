#pragma once
// A slave node and the point of a master element it follows: f_node = Σ w_j f_{m_j}.
#include <array>
#include <vector>

namespace sutura::constraints {

struct FollowPoint {
  int node = -1;  // the slave node
  int count = 0;  // masters used: 1 (a node), 2 (an edge), 3 (a triangle)
  std::array<int, 3> masters{-1, -1, -1};
  std::array<double, 3> weights{0, 0, 0};  // barycentric, sum 1
  int element = -1;                        // master edge / triangle index in the master list
  double distance = 0;  // m: |slave rest position − followed point| in the rest configuration
  std::vector<int> masterNodes() const { return {masters.begin(), masters.begin() + count}; }
  std::vector<double> masterWeights() const { return {weights.begin(), weights.begin() + count}; }
};

}  // namespace sutura::constraints
