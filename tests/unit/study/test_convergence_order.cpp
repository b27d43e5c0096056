// The observed order and Richardson value of sutura-study convergence: exact on
// q = q_inf + C h^p with unequal refinement ratios, and refusing what has no order.
#include <gtest/gtest.h>

#include <cmath>

#include "tools/study/ConvergenceOrder.h"

namespace sutura::study {
namespace {

double power(double n, double qInf, double c, double p) { return qInf + c * std::pow(1.0 / n, p); }

TEST(ConvergenceOrder, RecoversOrderAndLimitWithUnequalRatios) {
  for (double p : {0.65, 1.0, 2.0, 3.5}) {
    const double n1 = 8, n2 = 12, n3 = 20;  // ratios 1.5 and 1.67
    const ObservedOrder o = observedOrder(n1, power(n1, 0.0104, 0.3, p), n2, power(n2, 0.0104, 0.3, p), n3,
                                          power(n3, 0.0104, 0.3, p));
    ASSERT_TRUE(o.valid) << o.reason;
    EXPECT_NEAR(o.order, p, 1e-8);
    EXPECT_NEAR(o.extrapolated, 0.0104, 1e-12);
  }
  // Decreasing towards the limit works the same (C < 0).
  const ObservedOrder d =
      observedOrder(6, power(6, 1.0, -2.0, 1.0), 8, power(8, 1.0, -2.0, 1.0), 10, power(10, 1.0, -2.0, 1.0));
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.order, 1.0, 1e-8);
  EXPECT_NEAR(d.extrapolated, 1.0, 1e-12);
}

TEST(ConvergenceOrder, LogarithmicGrowthAndOscillationHaveNoOrder) {
  // A singular energy, q = a + b ln n (docs/studies/corner.md): slower than any power.
  auto logGrowth = [](double n) { return 0.1 + 0.075 * std::log(n); };
  const ObservedOrder g = observedOrder(4, logGrowth(4), 8, logGrowth(8), 16, logGrowth(16));
  EXPECT_FALSE(g.valid);
  EXPECT_EQ(g.reason, "slower than log");
  const ObservedOrder o = observedOrder(6, 1.0, 8, 1.2, 10, 1.1);
  EXPECT_FALSE(o.valid);
  EXPECT_EQ(o.reason, "not monotone");
  EXPECT_FALSE(observedOrder(8, 1.0, 6, 1.1, 10, 1.2).valid) << "resolutions must increase";
}

}  // namespace
}  // namespace sutura::study
