// The peak-control-effort extension of the step metrics (hand-computed values).
#include <gtest/gtest.h>

#include "host/analysis/step_metrics.hpp"

namespace lazo {
namespace analysis {
namespace {

TEST(LtiControlEffort, PeakIsTheLargestMagnitudeAfterTheStep) {
  const std::vector<double> t = {0, 1, 2, 3, 4};
  const std::vector<double> u = {9, 1.5, -2.5, 1.2, 1.0};
  const auto c = controlEffort(t, u, 1);
  EXPECT_EQ(c.peak, 2.5);
  EXPECT_EQ(c.peakTime, 1);
  EXPECT_EQ(c.max, 1.5);
  EXPECT_EQ(c.min, -2.5);
  EXPECT_EQ(c.finalValue, 1.0);
  EXPECT_THROW(controlEffort(t, {1, 2}, 0), std::invalid_argument);
}

TEST(LtiStepMetrics, BothSettlingDefinitions) {
  // Step from 1 to 2 with y ending at 2.03: band on the final value is 2 % of 2.03 = 0.0406;
  // band on the span |yf - yi| = 1.03 is 0.0206. A sample at 2.06 is inside the first only.
  const std::vector<double> t = {0, 1, 2, 3, 4};
  const std::vector<double> y = {1.0, 1.9, 2.06, 2.03, 2.03};
  StepMetricsOptions o;
  o.basis = SettlingBand::kFinalValue;
  EXPECT_EQ(*stepMetrics(t, y, 0, 1, 2, o).settlingTime, 2);
  o.basis = SettlingBand::kSpan;
  EXPECT_EQ(*stepMetrics(t, y, 0, 1, 2, o).settlingTime, 3);
}

}  // namespace
}  // namespace analysis
}  // namespace lazo
