// Axis ticks of the line plots: round spacings, every multiple within the range, labels with
// the decimals the spacing needs.
#include <gtest/gtest.h>

#include "framework/io/PlotTicks.h"

namespace sutura {
namespace {

TEST(PlotTicks, StepIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(tickStep(0, 1, 5), 0.2);
  EXPECT_DOUBLE_EQ(tickStep(0.16134, 0.290027, 4), 0.05);
  EXPECT_DOUBLE_EQ(tickStep(-3e-3, 7e-3, 6), 2e-3);
  EXPECT_DOUBLE_EQ(tickStep(0, 900, 3), 500);
}

TEST(PlotTicks, TicksAreTheMultiplesWithinTheRange) {
  const std::vector<double> t = ticksWithin(0.15, 0.30, 0.05);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t.front(), 0.15, 1e-15);
  EXPECT_NEAR(t.back(), 0.30, 1e-15);
  const std::vector<double> inner = ticksWithin(0.16, 0.29, 0.05);
  ASSERT_EQ(inner.size(), 2u);
  EXPECT_NEAR(inner[0], 0.20, 1e-15);
  EXPECT_NEAR(inner[1], 0.25, 1e-15);
  EXPECT_EQ(ticksWithin(-1, 1, 1).size(), 3u);
}

TEST(PlotTicks, LabelsCarryTheDecimalsOfTheStep) {
  EXPECT_EQ(tickLabel(0.25, 0.05), "0.25");
  EXPECT_EQ(tickLabel(0.2, 0.05), "0.20");
  EXPECT_EQ(tickLabel(500, 500), "500");
  EXPECT_EQ(tickLabel(-1e-19, 0.1), "0.0");  // no "-0.0" from rounding
}

}  // namespace
}  // namespace sutura
