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

TEST(LtiStepMetrics, OvershootIsPercentOfTheStepInTheStepsDirection) {
  // The README's falling edge: reference 3.5 -> 1 V, the output dips to 0.94 V and ends at
  // 0.96 V. Beyond the target in the step's direction: 1 - 0.94 = 0.06 V, which is 2.4 % of the
  // 2.5 V step (the seed's basis, % of the 1 V target, would say 6 %). stepinfo's variant with
  // the final value: 100 (0.96 - 0.94) / |0.96 - 3.5| = 0.7874 %.
  const std::vector<double> t = {0, 1, 2, 3, 4};
  const std::vector<double> y = {3.5, 2.0, 0.94, 0.95, 0.96};
  StepMetricsOptions o;
  o.stepFrom = 3.5;
  const auto m = stepMetrics(t, y, 0, 3.5, 1.0, o);
  EXPECT_DOUBLE_EQ(m.step, -2.5);
  EXPECT_DOUBLE_EQ(m.peak, 0.94);
  EXPECT_NEAR(m.overshoot, 0.06, 1e-12);
  EXPECT_NEAR(m.overshootPercent, 2.4, 1e-10);
  EXPECT_NEAR(m.overshootPercentStepinfo, 100 * 0.02 / 2.54, 1e-10);
  // The step from yi when stepFrom is not given: the output started at 3.6 V, a 2.6 V step.
  const auto fromY = stepMetrics(t, {3.6, 2.0, 0.94, 0.95, 0.96}, 0, 3.6, 1.0);
  EXPECT_NEAR(fromY.overshootPercent, 100 * 0.06 / 2.6, 1e-10);
  // A rising step 1 -> 3.5 V that peaks at 3.52 V: 0.02 V, 0.8 % of the step.
  const auto up = stepMetrics(t, {1.0, 3.0, 3.52, 3.5, 3.5}, 0, 1.0, 3.5);
  EXPECT_NEAR(up.overshootPercent, 0.8, 1e-10);
  EXPECT_DOUBLE_EQ(up.step, 2.5);
}

}  // namespace
}  // namespace analysis
}  // namespace lazo
