#pragma once
/// Incremental (velocity-form) PI/PID difference equation, one source for the firmware's
/// fixed-point loop and the host's floating-point case studies.
///
///   u(k) = u(k-1) + g0 e(k) + g1 e(k-1) [+ g2 e(k-2)],   u clamped to [lo, hi]
///
/// The seed's PI (001, eq. 36) is g0 = K, g1 = -K z; the seed's PID (000, item 6) is
/// g0 = A1, g1 = B1, g2 = C1. What is stored as u(k-1) is the anti-windup policy.
///
/// A sample is split in two phases (Astrom and Wittenmark's "compute output, then update state"):
/// output(e) needs one multiply, so the time from the ADC result to the actuator is short, and
/// update() prepares the terms of the past errors for the next sample. step() does both.
#include <stdint.h>

namespace lazo {
namespace core {

enum class AntiWindup : uint8_t {
  kNone,         ///< Seed firmware: u(k-1) stored before clamping (bounded only by the format).
  kClampState,   ///< u(k-1) stored after clamping.
  kConditional,  ///< Positional PI u = Kp e + I; I integrates only while it does not deepen
                 ///< saturation (PI only).
};

/// Arithmetic of the firmware: SignalQ1 error, GainQ15 gains, StateQ16 state, PWM-count output.
/// Every sum below is bounded by the types: |g e| <= 2^15 * 2046 < 2^27.
struct CountsArithmetic {
  using Sample = int16_t;
  using Gain = int16_t;
  using Accum = int32_t;
  using Output = int16_t;
  static constexpr Accum kInt32Max = 2147483647;
  static constexpr Accum kProductBound = int32_t(32768) * 2046;
  static Accum mul(Gain g, Sample e) { return int32_t(g) * e; }
  /// Floor to whole PWM counts (the high word), as the seed's float-to-int analogWrite()
  /// truncates.
  static Output toOutput(Accum a) { return static_cast<Output>(a >> 16); }
  static Accum fromOutput(Output o) { return static_cast<Accum>(int32_t(o) << 16); }
  /// Clamps to +-bound, bound a multiple of 2^16: compares the high words only.
  static Accum saturate(Accum a, Accum bound) {
    const int16_t high = static_cast<int16_t>(a >> 16);
    const int16_t highBound = static_cast<int16_t>(bound >> 16);
    if (high >= highBound) return bound;
    if (high < -highBound) return -bound;
    return a;
  }
  /// Largest state, in whole PWM counts, whose sum with kTaps products still fits int32_t.
  template <int kTaps>
  static constexpr Accum stateBound() {
    return Accum(((kInt32Max - kTaps * kProductBound) >> 16) - 1) << 16;
  }
};
static_assert(CountsArithmetic::stateBound<3>() + 3 * CountsArithmetic::kProductBound <=
                  CountsArithmetic::kInt32Max,
              "state plus every product fits int32_t");

/// Arithmetic of the host: plain doubles in the caller's units, state unbounded.
struct RealArithmetic {
  using Sample = double;
  using Gain = double;
  using Accum = double;
  using Output = double;
  static Accum mul(Gain g, Sample e) { return g * e; }
  static Output toOutput(Accum a) { return a; }
  static Accum fromOutput(Output o) { return o; }
  static Accum saturate(Accum a, Accum bound) {
    return a > bound ? bound : (a < -bound ? -bound : a);
  }
  template <int kTaps>
  static constexpr Accum stateBound() {
    return __DBL_MAX__;
  }
};

template <class Arith, int kTaps, AntiWindup kMode = AntiWindup::kNone>
class DifferenceEquation {
  static_assert(kTaps == 2 || kTaps == 3, "PI (2 taps) or PID (3 taps)");
  static_assert(kMode != AntiWindup::kConditional || kTaps == 2, "conditional integration is PI");

 public:
  using Sample = typename Arith::Sample;
  using Gain = typename Arith::Gain;
  using Accum = typename Arith::Accum;
  using Output = typename Arith::Output;
  static constexpr Accum kStateBound = Arith::template stateBound<kTaps>();

  struct Gains {
    Gain g0;
    Gain g1;
    Gain g2;  ///< ignored for kTaps == 2
  };

  constexpr DifferenceEquation(Gains gains, Output lo, Output hi)
      : gains_(gains), lo_(lo), hi_(hi) {}

  /// Output phase: e(k) in, clamped u(k) out. Call update() before the next output().
  Output output(Sample e) {
    if (kMode == AntiWindup::kConditional) {
      // Positional PI C(z) = Kp + Ki z / (z - 1), Kp = -g1, Ki = g0 + g1 (the same C(z)):
      // u(k) = Kp e + I(k-1) + Ki e = g0 e + I(k-1).
      e1_ = e;
      const Output u = Arith::toOutput(prepared_ + Arith::mul(gains_.g0, e));
      saturation_ = u > hi_ ? 1 : (u < lo_ ? -1 : 0);
      return clampOutput(u);
    }
    Accum next = prepared_ + Arith::mul(gains_.g0, e);
    // Clamping the stored state to the output range leaves the clamped output unchanged.
    next = kMode == AntiWindup::kClampState ? clampState(next) : Arith::saturate(next, kStateBound);
    state_ = next;
    if (kTaps == 3) e2_ = e1_;
    e1_ = e;
    return clampOutput(Arith::toOutput(next));
  }

  /// Update phase: prepares the past-error terms of the next output().
  void update() {
    if (kMode == AntiWindup::kConditional) {
      // Integrate only while the output is not saturated, or when the error drives it back.
      const Gain ki = static_cast<Gain>(gains_.g0 + gains_.g1);
      const bool deepens =
          (saturation_ > 0 && e1_ > Sample()) || (saturation_ < 0 && e1_ < Sample());
      if (!deepens) state_ = Arith::saturate(state_ + Arith::mul(ki, e1_), kStateBound);
      prepared_ = state_;
      return;
    }
    prepared_ = state_ + Arith::mul(gains_.g1, e1_);
    if (kTaps == 3) prepared_ += Arith::mul(gains_.g2, e2_);
  }

  /// One whole sample: output(e), then update().
  Output step(Sample e) {
    const Output u = output(e);
    update();
    return u;
  }

  /// Stored u(k-1) (the integrator of the positional form), in Accum units.
  Accum state() const { return state_; }

 private:
  Output clampOutput(Output u) const { return u < lo_ ? lo_ : (u > hi_ ? hi_ : u); }
  Accum clampState(Accum s) const {
    const Accum lo = Arith::fromOutput(lo_);
    const Accum hi = Arith::fromOutput(hi_);
    return s < lo ? lo : (s > hi ? hi : s);
  }

  Gains gains_;
  Output lo_;
  Output hi_;
  Accum state_ = Accum();
  Accum prepared_ = Accum();  ///< state + the past-error products, for the next output()
  Sample e1_ = Sample();
  Sample e2_ = Sample();
  int8_t saturation_ = 0;  ///< kConditional: +1 above hi, -1 below lo at the last output()
};

}  // namespace core
}  // namespace lazo
