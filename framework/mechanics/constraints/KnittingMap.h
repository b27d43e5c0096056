#pragma once
// The paper's suturing map g (§3.2, §6.1): each node of the slave curve follows the
// point of the master curve at the same relative arc length from the start point,
// f_n = λα f_α + λβ f_β, the barycentric weights computed once in the rest configuration.
#include <vector>

#include "framework/mechanics/constraints/CurveParametrisation.h"
#include "framework/mechanics/constraints/FollowPoint.h"

namespace sutura::constraints {

// One entry per slave node, in slave order from the start. The curves may have
// different node counts. The slave's first node maps to the master's first node and its
// last node to the master's last node (count 1, weight 1); the others to an edge
// (count 2). A slave node that is itself the master point it would follow (a shared end
// such as the apex A) gets no entry. `distance` is the rest distance between the slave
// node and its master point (informative: the gap the suture closes).
std::vector<FollowPoint> knittingMap(const CurveParametrisation& slave, const CurveParametrisation& master,
                                     const Eigen::Matrix3Xd& points);

}  // namespace sutura::constraints
