#include "tools/study/ConvergenceOrder.h"

#include <cmath>

namespace sutura::study {
namespace {

// (h1^p - h2^p) / (h2^p - h3^p) for h1 > h2 > h3 > 0: increasing in p, from
// ln(h1/h2) / ln(h2/h3) at p -> 0 to infinity.
double differenceRatio(double p, double h1, double h2, double h3) {
  return (std::pow(h1, p) - std::pow(h2, p)) / (std::pow(h2, p) - std::pow(h3, p));
}

}  // namespace

ObservedOrder observedOrder(double n1, double q1, double n2, double q2, double n3, double q3) {
  ObservedOrder o;
  if (!(n1 > 0 && n1 < n2 && n2 < n3) || !std::isfinite(q1) || !std::isfinite(q2) || !std::isfinite(q3)) {
    o.reason = "needs three increasing resolutions and finite values";
    return o;
  }
  const double h1 = 1 / n1, h2 = 1 / n2, h3 = 1 / n3;
  const double d12 = q1 - q2, d23 = q2 - q3;
  if (d23 == 0 && d12 == 0) {
    o.valid = true, o.order = INFINITY, o.extrapolated = q3;  // already exact
    return o;
  }
  if (d23 == 0 || d12 / d23 <= 0) {
    o.reason = "not monotone";
    return o;
  }
  const double ratio = d12 / d23;
  const double pLow = 1e-6, pHigh = 20;
  if (ratio <= differenceRatio(pLow, h1, h2, h3)) {
    o.reason = "slower than log";
    return o;
  }
  if (ratio >= differenceRatio(pHigh, h1, h2, h3)) {
    o.reason = "order > 20";
    return o;
  }
  double lo = pLow, hi = pHigh;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (differenceRatio(mid, h1, h2, h3) < ratio ? lo : hi) = mid;
  }
  const double p = 0.5 * (lo + hi);
  const double c = d23 / (std::pow(h2, p) - std::pow(h3, p));
  o.valid = true;
  o.order = p;
  o.extrapolated = q3 - c * std::pow(h3, p);
  return o;
}

}  // namespace sutura::study
