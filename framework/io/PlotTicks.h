#pragma once
// Round axis ticks for the line plots (the report's convergence plots, the studies' plots):
// spacings of 1, 2 or 5 x 10^k and labels with just the decimals the spacing needs.
#include <string>
#include <vector>

namespace sutura {

// Tick spacing (1, 2, 5 x 10^k) giving about `target` intervals over [lo, hi] (hi > lo).
double tickStep(double lo, double hi, int target);

// The multiples of `step` within [lo, hi] (a little tolerance at both ends).
std::vector<double> ticksWithin(double lo, double hi, double step);

// `v` with as many decimals as `step` needs; an exact 0 for values within rounding of it.
std::string tickLabel(double v, double step);

}  // namespace sutura
