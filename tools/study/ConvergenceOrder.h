#pragma once
// Observed order of convergence and Richardson extrapolation of one quantity computed on
// three meshes, for a quantity that behaves like q(h) = q∞ + C h^p with the mesh size
// h ∝ 1 / resolution. The refinement ratios need not be equal (resolutions 8, 10, 12).
//
// When the three values are not monotone (oscillation, noise) or change no faster than
// a logarithm (q ≈ a + b ln n: the observed order tends to 0), there is no order and no
// extrapolation; `reason` says which. A quantity that grows like ln n (a singular energy)
// shows up as "slower than log".
#include <string>

namespace sutura::study {

struct ObservedOrder {
  bool valid = false;
  double order = 0;         // p
  double extrapolated = 0;  // q∞
  std::string reason;       // why not valid
};

// resolutions n1 < n2 < n3 (h ∝ 1/n) and the values there.
ObservedOrder observedOrder(double n1, double q1, double n2, double q2, double n3, double q3);

}  // namespace sutura::study
