// `lazo step-test`'s stillness at U0 (host/board/step_test: holdStillness) on closed-form holds:
// a ladder's output decaying with its two time constants, printed as the telemetry prints it
// (two decimals), and an output that does not move.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "host/board/step_test.hpp"

namespace {

using lazo::board::holdStillness;

// y(t) = 1 + a e^(-t/slow) + b e^(-t/fast) at 0.1-s samples, rounded to 10 mV.
std::vector<double> hold(double seconds, double a, double slow, double b, double fast) {
  std::vector<double> y;
  for (int k = 0; k * 0.1 < seconds; ++k) {
    const double t = k * 0.1;
    y.push_back(std::round(100 * (1 + a * std::exp(-t / slow) + b * std::exp(-t / fast))) / 100);
  }
  return y;
}

TEST(StepTestStillness, AnOutputThatDoesNotMoveIsStillAfterTheShortestHold) {
  EXPECT_FALSE(holdStillness(std::vector<double>(29, 1.0), 3, 3, 0.001).still);
  const auto r = holdStillness(std::vector<double>(30, 1.0), 3, 3, 0.001);
  EXPECT_TRUE(r.still);
  EXPECT_FALSE(r.estimated);
  EXPECT_EQ(r.slope, 0);
}

TEST(StepTestStillness, TheTimeConstantComesFromTheHoldsDecay) {
  // The slow ladder: a 5.8-s mode 1 V from its end, a 0.85-s one of the other sign. The
  // estimate from the thirds of 12 s of hold: 5.8 s to 30 % above it (the fast mode in the first
  // third lengthens it: a longer wait, never a shorter one; 7.09 s here).
  const auto r = holdStillness(hold(12, 1.0, 5.8, -0.2, 0.85), 3, 3, 0.001);
  ASSERT_TRUE(r.estimated);
  EXPECT_GE(r.tau, 5.8);
  EXPECT_LE(r.tau, 1.3 * 5.8);
  EXPECT_FALSE(r.still);
}

TEST(StepTestStillness, StillOnlyOnceWhatIsLeftIsBelowTheFractionOfTheStep) {
  // 1 V from the end at the start, tau 5.8 s: left = 1 V e^(-t/5.8); the closed form says it is
  // below 3 mV (0.1 % of a 3 V step) after 5.8 ln(1000/3) = 33.7 s. The telemetry's 10-mV steps
  // hide the last few mV, so the verdict comes when no step was seen in the last time
  // constant: between 25 s (left 13 mV) and 45 s.
  double first = -1;
  for (double t = 3; t < 80; t += 0.1) {
    const auto h = hold(t, 1.0, 5.8, -0.2, 0.85);
    if (holdStillness(h, 3, 3, 0.001).still) {
      first = h.size() * 0.1;
      break;
    }
  }
  std::printf("[ step-test ] 1 V at tau 5.8 s: still after %.1f s of hold (left %.1f mV)\n", first,
              1e3 * std::exp(-first / 5.8));
  EXPECT_GE(first, 25);
  EXPECT_LE(first, 45);
  // The old rule (10 mV over 3 s) took it at y - 1 = 19 mV (slope 3.3 mV/s, 18 s).
}

}  // namespace
