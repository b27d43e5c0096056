#include "framework/mechanics/EnergyTerm.h"

#include <vector>

#include "framework/mechanics/ElementProjection.h"

namespace sutura {

// Element by element through evaluateElement: lane l's entries gathered from and written back
// to their interleaved places.
bool EnergyTerm::evaluateLanes(int first, int count, const double* xe, double* value, double* grad,
                               double* hess) const {
  const int m = 3 * nodesPerElement();
  std::vector<double> x(m), g(grad ? m : 0), h(hess ? m * m : 0);
  for (int l = 0; l < count; ++l) {
    for (int i = 0; i < m; ++i) x[i] = xe[i * kLanes + l];
    if (!evaluateElement(first + l, x.data(), value[l], grad ? g.data() : nullptr, hess ? h.data() : nullptr))
      return false;
    if (grad)
      for (int i = 0; i < m; ++i) grad[i * kLanes + l] = g[i];
    if (hess)
      for (int i = 0; i < m * m; ++i) hess[i * kLanes + l] = h[i];
  }
  return true;
}

bool EnergyTerm::projectElementHessian(int, const double*, double* hess) const {
  return projectPositiveSemidefinite(hess, 3 * nodesPerElement());
}

}  // namespace sutura
