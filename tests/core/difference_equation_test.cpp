// The fixed-point PI of the firmware against a float reference of the seed's difference equation
// (001, eq. 36 and Listing 1), written here independently of the core.
#include "firmware/core/difference_equation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "firmware/core/application.hpp"
#include "firmware/core/signal_format.hpp"

namespace {

using lazo::core::AntiWindup;
using lazo::core::CountsArithmetic;
using lazo::core::DifferenceEquation;
using lazo::core::RealArithmetic;

constexpr double kK = 1.5996, kZ = 0.9594;

// Listing 1 in volts: u = u_prev + K e - Z K e_prev; stored before (kNone) or after clamping.
struct FloatPi {
  AntiWindup mode;
  double uPrev = 0, ePrev = 0, integral = 0;
  double step(double e) {
    if (mode == AntiWindup::kConditional) {
      // C(z) = K z + K (1 - z) z / (z - 1): integrate only while not deepening saturation.
      double next = integral + kK * (1 - kZ) * e;
      double u = kK * kZ * e + next;
      if (u > 5) {
        u = 5;
        if (e > 0) next = integral;
      } else if (u < 0) {
        u = 0;
        if (e < 0) next = integral;
      }
      integral = next;
      return u;
    }
    double u = uPrev + kK * e - kZ * kK * ePrev;
    ePrev = e;
    const double clamped = std::clamp(u, 0.0, 5.0);
    uPrev = mode == AntiWindup::kNone ? u : clamped;
    return clamped;
  }
};

template <AntiWindup kMode>
DifferenceEquation<CountsArithmetic, 2, kMode> seedPi() {
  return {{lazo::core::voltsPerVoltToGainQ15(kK), lazo::core::voltsPerVoltToGainQ15(-kK * kZ), 0},
          0,
          255};
}

// Random errors the loop can see (reference levels minus ADC readings, in SignalQ1), in runs of one
// square-wave period from rest: open loop, a rounding difference is never corrected, so longer
// runs compare the gains' rounding, not the arithmetic. Closed-loop runs of the seed scenarios are
// in tests/host/closed_loop_test.cpp.
template <AntiWindup kMode>
void expectWithinOnePwmCount(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> adc(0, 1023);
  std::bernoulli_distribution high(0.5);
  int16_t r = lazo::core::kReferenceHighQ1;
  auto pi = seedPi<kMode>();
  FloatPi reference{kMode};
  for (int k = 0; k < 20000; ++k) {
    if (k % 120 == 0) {
      pi = seedPi<kMode>();
      reference = FloatPi{kMode};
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
  expectWithinOnePwmCount<AntiWindup::kNone>(1);
}
TEST(DifferenceEquation, ClampStateMatchesFloatWithinOnePwmCount) {
  expectWithinOnePwmCount<AntiWindup::kClampState>(2);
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
  auto pi = seedPi<AntiWindup::kNone>();
  EXPECT_EQ(pi.step(2046), 255);  // +1023 counts of error: saturates high
  auto low = seedPi<AntiWindup::kNone>();
  EXPECT_EQ(low.step(-2046), 0);
}

TEST(DifferenceEquation, WindupStoresUnclampedStateAndClampedDoesNot) {
  auto windup = seedPi<AntiWindup::kNone>();
  auto clamped = seedPi<AntiWindup::kClampState>();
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

TEST(DifferenceEquation, FullScaleErrorForAMillionStepsNeverOverflows) {
  // Bounds by construction: the state saturates at kStateBound and the output stays clamped.
  for (int16_t e : {int16_t(2046), int16_t(-2046)}) {
    auto pi = seedPi<AntiWindup::kNone>();
    for (int k = 0; k < 1000000; ++k) {
      const int u = pi.step(e);
      ASSERT_EQ(u, e > 0 ? 255 : 0);
    }
    EXPECT_EQ(pi.state(), e > 0 ? pi.kStateBound : -pi.kStateBound);
  }
}

TEST(DifferenceEquation, ExtremeGainsAndErrorsStayInRange) {
  using Pid = DifferenceEquation<CountsArithmetic, 3>;
  // The worst case the types allow: every gain at its extreme, errors alternating at full scale.
  Pid pid({-32768, -32768, -32768}, 0, 255);
  for (int k = 0; k < 100000; ++k) {
    const int16_t e = k % 2 ? 2046 : -2046;
    const int u = pid.step(e);
    ASSERT_GE(u, 0);
    ASSERT_LE(u, 255);
    ASSERT_LE(std::llabs(pid.state()), pid.kStateBound);
  }
  static_assert(Pid::kStateBound + 3 * CountsArithmetic::kProductBound <= 2147483647LL,
                "state plus every product fits int32");
  // Every sum the PID forms, in 64 bits, stays inside int32_t.
  EXPECT_LE(int64_t(Pid::kStateBound) + 3 * int64_t(32768) * 2046, int64_t(INT32_MAX));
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
