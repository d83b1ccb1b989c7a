// The fixed-point PI of the firmware against the double reference model of the seed's difference
// equation (001, eq. 36 and Listing 1), tests/support/seed_pi_model.hpp.
#include "firmware/core/difference_equation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "firmware/core/reference.hpp"
#include "firmware/core/signal_format.hpp"
#include "tests/support/seed_pi_model.hpp"

namespace {

using lazo::core::AntiWindup;
using lazo::core::CountsArithmetic;
using lazo::core::DifferenceEquation;
using lazo::core::RealArithmetic;
using lazo::test::SeedPiModel;

constexpr double kK = 1.5996, kZ = 0.9594;

DifferenceEquation<CountsArithmetic, 2> seedPi(AntiWindup mode) {
  return {{lazo::core::voltsPerVoltToGainQ15(kK), lazo::core::voltsPerVoltToGainQ15(-kK * kZ), 0},
          0,
          255,
          mode};
}

// Random errors the loop can see (reference levels minus ADC readings, in SignalQ1), in runs of one
// square-wave period from rest: open loop, a rounding difference is never corrected, so longer
// runs compare the gains' rounding, not the arithmetic. Closed-loop runs of the seed scenarios are
// in tests/sim/host_run_test.cpp.
void expectWithinOnePwmCount(AntiWindup mode, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> adc(0, 1023);
  std::bernoulli_distribution high(0.5);
  int16_t r = lazo::core::kReferenceHighQ1;
  auto pi = seedPi(mode);
  SeedPiModel reference(mode);
  for (int k = 0; k < 20000; ++k) {
    if (k % 120 == 0) {
      pi = seedPi(mode);
      reference = SeedPiModel(mode);
    }
    if (k % 60 == 0) r = high(rng) ? lazo::core::kReferenceHighQ1 : lazo::core::kReferenceLowQ1;
    // A slowly moving output with occasional jumps keeps the loop in and out of saturation.
    const uint16_t y =
        k % 97 == 0 ? adc(rng) : uint16_t(std::clamp(512 + int((k % 400) - 200), 0, 1023));
    const int16_t e = int16_t(r - lazo::core::adcToSignalQ1(y));
    const int fixedU = pi.step(e);
    const double floatU = reference.step(e / 2.0 * 5.0 / 1023.0);
    // The firmware truncates volts * 51 to a PWM count, as analogWrite(float) does.
    const int floatCounts = int(std::floor(floatU * 51.0 + 1e-9));
    ASSERT_LE(std::abs(fixedU - floatCounts), 1) << "step " << k;
  }
}

TEST(DifferenceEquation, WindupMatchesFloatWithinOnePwmCount) {
  expectWithinOnePwmCount(AntiWindup::kNone, 1);
}
TEST(DifferenceEquation, ClampStateMatchesFloatWithinOnePwmCount) {
  expectWithinOnePwmCount(AntiWindup::kClampState, 2);
}

TEST(DifferenceEquation, StepByStepAgainstClosedForm) {
  // Constant error e from rest: u(k) = K e + k K (1 - z) e (unclamped), exact in RealArithmetic.
  DifferenceEquation<RealArithmetic, 2> pi({kK, -kK * kZ, 0}, -1e9, 1e9);
  const double e = 0.25;
  for (int k = 0; k < 50; ++k) {
    EXPECT_NEAR(pi.step(e), kK * e + k * kK * (1 - kZ) * e, 1e-12);
  }
}

TEST(DifferenceEquation, ClampsOutputToPwmRange) {
  auto pi = seedPi(AntiWindup::kNone);
  EXPECT_EQ(pi.step(2046), 255);  // +1023 counts of error: saturates high
  auto low = seedPi(AntiWindup::kNone);
  EXPECT_EQ(low.step(-2046), 0);
}

TEST(DifferenceEquation, WindupStoresUnclampedStateAndClampedDoesNot) {
  auto windup = seedPi(AntiWindup::kNone);
  auto clamped = seedPi(AntiWindup::kClampState);
  for (int k = 0; k < 30; ++k) {
    windup.step(-500);
    clamped.step(-500);
  }
  EXPECT_LT(windup.state(), 0);   // wound below 0 V
  EXPECT_EQ(clamped.state(), 0);  // held at the clamp
  // Back to a positive error: the clamped controller leaves saturation at once, the wound one
  // later.
  EXPECT_GT(clamped.step(250), 0);
  EXPECT_EQ(windup.step(250), 0);
}

TEST(DifferenceEquation, WindupIsBoundedToOneSpanBeyondTheLimits) {
  // A fault that holds the error at full scale for 10^6 samples (28 h): the wound state stops at
  // one output span (255 counts) beyond the limit, so the output leaves the rail within the few
  // samples the stored span takes to unwind, not after as long as the fault lasted.
  for (int16_t e : {int16_t(2046), int16_t(-2046)}) {
    auto pi = seedPi(AntiWindup::kNone);
    for (int k = 0; k < 1000000; ++k) {
      const int u = pi.step(e);
      ASSERT_EQ(u, e > 0 ? 255 : 0);
    }
    EXPECT_EQ(pi.state(), (e > 0 ? 510 : -255) * 65536);
    int samples = 0;
    while (pi.step(int16_t(-e / 8)) == (e > 0 ? 255 : 0)) ++samples;
    // The closed form: the state moves by K (1 - z0) e/8 = 0.0649 x 255.75 / 2 counts a sample
    // after the first K e/8 step; 255 counts take about 30 samples.
    EXPECT_LT(samples, 40) << e;
  }
}

TEST(DifferenceEquation, ExtremeGainsAndErrorsStayInRange) {
  using Pid = DifferenceEquation<CountsArithmetic, 3>;
  // The worst case the types allow: every gain at its extreme, errors alternating at full scale.
  Pid pid({-32768, -32768, -32768}, 0, 255, AntiWindup::kNone);
  for (int k = 0; k < 100000; ++k) {
    const int16_t e = k % 2 ? 2046 : -2046;
    const int u = pid.step(e);
    ASSERT_GE(u, 0);
    ASSERT_LE(u, 255);
    ASSERT_GE(pid.state(), -255 * 65536);
    ASSERT_LE(pid.state(), 510 * 65536);
  }
  // Every sum the PID forms, in 64 bits, stays inside int32_t: the state bound and three products.
  EXPECT_LE(int64_t(510) * 65536 + 3 * int64_t(32768) * 2046, int64_t(INT32_MAX));
}

TEST(DifferenceEquation, RestartIsBumpless) {
  // After restart(u, e) a constant error e adds only the integral action K (1 - z0) e to u in the
  // velocity form; the positional form (conditional) gives u itself and integrates after.
  for (AntiWindup mode : {AntiWindup::kNone, AntiWindup::kClampState, AntiWindup::kConditional}) {
    DifferenceEquation<RealArithmetic, 2> pi({kK, -kK * kZ, 0}, 0, 5, mode);
    pi.restart(2.0, 0.1);
    const double integral = kK * (1 - kZ) * 0.1;
    if (mode == AntiWindup::kConditional) {
      EXPECT_NEAR(pi.step(0.1), 2.0, 1e-12);
      EXPECT_NEAR(pi.step(0.1), 2.0 + integral, 1e-12);
    } else {
      EXPECT_NEAR(pi.step(0.1), 2.0 + integral, 1e-12) << int(mode);
    }
  }
}

TEST(DifferenceEquation, SeedPidVelocityFormWithRealArithmetic) {
  // Seed 000, item 6: A1, B1, C1 from Kp, Ki, Kd, Ts; constant error from rest gives
  // u(0) = A1 e, u(1) = (2 A1 + B1) e, u(k>=2) = u(k-1) + (A1 + B1 + C1) e = u(k-1) + Ki Ts e.
  const double kp = 2000, ki = 5000, kd = 10, ts = 0.01;
  const double a1 = (2 * kp * ts + ki * ts * ts + 2 * kd) / (2 * ts);
  const double b1 = (-2 * kp * ts + ki * ts * ts - 4 * kd) / (2 * ts);
  const double c1 = kd / ts;
  DifferenceEquation<RealArithmetic, 3> pid({a1, b1, c1}, -1e9, 1e9);
  const double e = 1e-3;
  EXPECT_NEAR(pid.step(e), a1 * e, 1e-9);
  EXPECT_NEAR(pid.step(e), (2 * a1 + b1) * e, 1e-9);
  double u = (2 * a1 + b1) * e;
  for (int k = 2; k < 10; ++k) {
    u += ki * ts * e;
    EXPECT_NEAR(pid.step(e), u, 1e-9);
  }
}

}  // namespace
