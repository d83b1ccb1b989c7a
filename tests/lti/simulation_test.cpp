// Time responses against closed forms.
#include "host/lti/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "host/analysis/step_metrics.hpp"
#include "host/lti/conversions.hpp"
#include "host/lti/discretize.hpp"

namespace lazo {
namespace lti {
namespace {

using Tf = TransferFunction;

TEST(LtiSimulation, FirstOrderStepAndMetrics) {
  // y = 1 - e^{-t/tau}: rise (10-90 %) tau ln 9, 2 % settling tau ln 50.
  const double tau = 0.5, dt = 1e-4;
  const auto r = stepResponse(Tf::fromCoefficients({1}, {tau, 1}), 20 * tau, dt);
  for (size_t i = 0; i < r.t.size(); i += 997) {
    EXPECT_NEAR(r.output()[i], 1 - std::exp(-r.t[i] / tau), 1e-12);
  }
  analysis::StepMetricsOptions o;
  o.basis = analysis::SettlingBand::kFinalValue;
  const auto m = analysis::stepMetrics(r.t, r.output(), 0, 0, 1, o);
  ASSERT_TRUE(m.riseTime && m.settlingTime);
  EXPECT_NEAR(*m.riseTime, tau * std::log(9.0), 2 * dt);
  EXPECT_NEAR(*m.settlingTime, tau * std::log(50.0), 2 * dt);
  EXPECT_EQ(m.overshoot, 0);
  EXPECT_NEAR(m.steadyStateError, 0, 1e-8);
}

TEST(LtiSimulation, UnderdampedSecondOrderStepAndMetrics) {
  // wn^2/(s^2 + 2 zeta wn s + wn^2): y = 1 - e^{-zeta wn t} sin(wd t + acos zeta)/sqrt(1 - zeta^2),
  // peak at pi/wd, overshoot exp(-zeta pi / sqrt(1 - zeta^2)).
  const double wn = 2, zeta = 0.5, wd = wn * std::sqrt(1 - zeta * zeta), dt = 1e-4;
  const auto r = stepResponse(Tf::fromCoefficients({wn * wn}, {1, 2 * zeta * wn, wn * wn}), 20, dt);
  for (size_t i = 0; i < r.t.size(); i += 1013) {
    const double t = r.t[i];
    const double y = 1 - std::exp(-zeta * wn * t) * std::sin(wd * t + std::acos(zeta)) /
                             std::sqrt(1 - zeta * zeta);
    EXPECT_NEAR(r.output()[i], y, 1e-11);
  }
  const auto m = analysis::stepMetrics(r.t, r.output(), 0, 0, 1);
  EXPECT_NEAR(m.peakTime, kPi / wd, dt);
  // A unit step from 0 that settles at 1: percent of the step and stepinfo's coincide.
  EXPECT_NEAR(m.overshootPercent, 100 * std::exp(-zeta * kPi / std::sqrt(1 - zeta * zeta)), 1e-5);
  EXPECT_NEAR(m.overshootPercentStepinfo, m.overshootPercent, 1e-5);
}

TEST(LtiSimulation, FirstOrderHoldIsExactForARamp) {
  // 1/s driven by u = t: y = t^2/2 exactly on any grid with the linear hold; the zero-order
  // hold gives the left Riemann sum h^2 k (k - 1)/2.
  const std::vector<double> t = {0, 0.3, 1.0, 1.2, 2.0};
  const auto sys = toStateSpace(Tf::fromCoefficients({1}, {1, 0}));
  const auto lin = simulate(sys, t, t, InputHold::kLinear);
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(lin.output()[i], t[i] * t[i] / 2, 1e-14);
  const std::vector<double> g = timeGrid(1.0, 0.25);
  const auto zoh = simulate(sys, g, g, InputHold::kZero);
  EXPECT_NEAR(zoh.output().back(), 0.25 * 0.25 * 4 * 3 / 2, 1e-14);
}

TEST(LtiSimulation, DiscreteStepOfAnAccumulator) {
  // y[k] = sum_{i<k} u[i] for 1/(z - 1).
  const auto r = stepResponse(Tf::fromCoefficients({1}, {1, -1}, 0.5), 2.0);
  ASSERT_EQ(r.t.size(), 5u);
  EXPECT_EQ(r.output()[4], 4.0);
  EXPECT_EQ(r.t[4], 2.0);
}

TEST(LtiSimulation, UnityFeedbackStateSpaceGivesYAndU) {
  // P = 1/(s + 1), C = 2: y/r = 2/(s + 3), u/r = 2 (s + 1)/(s + 3).
  const auto loop =
      unityFeedback(toStateSpace(Tf::fromCoefficients({1}, {1, 1})), toStateSpace(Tf::gain(2)));
  const auto r = simulate(loop, timeGrid(5, 0.01), std::vector<double>(501, 1.0), InputHold::kZero);
  EXPECT_NEAR(r.output(0).back(), 2.0 / 3, 1e-6);
  EXPECT_NEAR(r.output(1).front(), 2.0, 1e-12);
  EXPECT_NEAR(r.output(1).back(), 2.0 / 3, 1e-6);
}

}  // namespace
}  // namespace lti
}  // namespace lazo
