#include "framework/io/PlotTicks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sutura {

double tickStep(double lo, double hi, int target) {
  const double raw = (hi - lo) / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::vector<double> ticksWithin(double lo, double hi, double step) {
  std::vector<double> ticks;
  const double slack = step * 1e-9;
  for (double k = std::ceil((lo - slack) / step); k * step <= hi + slack; k += 1) ticks.push_back(k * step);
  return ticks;
}

std::string tickLabel(double v, double step) {
  char b[32];
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::snprintf(b, sizeof b, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return b;
}

}  // namespace sutura
