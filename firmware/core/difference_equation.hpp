#pragma once
/// Incremental (velocity-form) PI/PID difference equation, one source for the firmware's
/// fixed-point loop and the host's floating-point case studies.
///
///   u(k) = u(k-1) + g0 e(k) + g1 e(k-1) [+ g2 e(k-2)],   u clamped to [lo, hi]
///
/// The seed's PI (001, eq. 36) is g0 = K, g1 = -K z; the seed's PID (000, item 6) is
/// g0 = A1, g1 = B1, g2 = C1. What is stored as u(k-1) is the anti-windup policy.
#include <stdint.h>

namespace lazo {
namespace core {

enum class AntiWindup : uint8_t {
  kNone,         ///< Seed firmware: u(k-1) stored before clamping (bounded only by the format).
  kClampState,   ///< u(k-1) stored after clamping.
  kConditional,  ///< Positional PI u = Kp e + I; I integrates only while it does not deepen
                 ///< saturation (PI only).
};

/// Arithmetic of the firmware: SignalQ4 error, GainQ15 gains, StateQ19 state, PWM-count output.
/// Every sum below is bounded by the types: |g e| <= 2^15 * 16368 < 2^29.
struct CountsArithmetic {
  using Sample = int16_t;
  using Gain = int16_t;
  using Accum = int32_t;
  using Output = int16_t;
  static constexpr int kShift = 19;
  static constexpr Accum kInt32Max = 2147483647;
  static constexpr Accum kProductBound = int32_t(32768) * 16368;
  static Accum mul(Gain g, Sample e) { return int32_t(g) * e; }
  /// Floor to whole PWM counts, as the seed's float-to-int analogWrite() truncates.
  static Output toOutput(Accum a) { return static_cast<Output>(a >> kShift); }
  static Accum fromOutput(Output o) { return static_cast<Accum>(int32_t(o) << kShift); }
  template <int kTaps>
  static constexpr Accum stateBound() {
    // Largest state whose sum with kTaps products still fits int32_t.
    return Accum((kInt32Max - kTaps * kProductBound) >> kShift) << kShift;
  }
};

/// Arithmetic of the host: plain doubles in the caller's units, state unbounded.
struct RealArithmetic {
  using Sample = double;
  using Gain = double;
  using Accum = double;
  using Output = double;
  static Accum mul(Gain g, Sample e) { return g * e; }
  static Output toOutput(Accum a) { return a; }
  static Accum fromOutput(Output o) { return o; }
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

  DifferenceEquation(Gains gains, Output lo, Output hi) : gains_(gains), lo_(lo), hi_(hi) {}

  /// One sample: error in, clamped command out.
  Output step(Sample e) {
    if (kMode == AntiWindup::kConditional) return stepPositional(e);
    Accum next = state_ + Arith::mul(gains_.g0, e) + Arith::mul(gains_.g1, e1_);
    if (kTaps == 3) next += Arith::mul(gains_.g2, e2_);
    e2_ = e1_;
    e1_ = e;
    Output u = clampOutput(Arith::toOutput(saturate(next, -kStateBound, kStateBound)));
    state_ = kMode == AntiWindup::kClampState ? clampState(next)
                                              : saturate(next, -kStateBound, kStateBound);
    return u;
  }

  /// Stored u(k-1) (the integrator of the positional form), in Accum units.
  Accum state() const { return state_; }
  void reset() { state_ = Accum(); e1_ = e2_ = Sample(); }

 private:
  // Positional PI, C(z) = Kp + Ki z / (z - 1) with Kp = -g1 and Ki = g0 + g1: the same C(z).
  Output stepPositional(Sample e) {
    const Gain kp = static_cast<Gain>(-gains_.g1);
    const Gain ki = static_cast<Gain>(gains_.g0 + gains_.g1);
    Accum integral = saturate(state_ + Arith::mul(ki, e), -kStateBound, kStateBound);
    Output u = Arith::toOutput(Arith::mul(kp, e) + integral);
    if (u > hi_) {
      u = hi_;
      if (e > Sample()) integral = state_;
    } else if (u < lo_) {
      u = lo_;
      if (e < Sample()) integral = state_;
    }
    state_ = integral;
    e1_ = e;
    return u;
  }

  Output clampOutput(Output u) const { return u < lo_ ? lo_ : (u > hi_ ? hi_ : u); }
  Accum clampState(Accum s) const {
    const Accum lo = Arith::fromOutput(lo_);
    const Accum hi = Arith::fromOutput(hi_);
    return s < lo ? lo : (s > hi ? hi : s);
  }
  static Accum saturate(Accum s, Accum lo, Accum hi) { return s < lo ? lo : (s > hi ? hi : s); }

  Gains gains_;
  Output lo_;
  Output hi_;
  Accum state_ = Accum();
  Sample e1_ = Sample();
  Sample e2_ = Sample();
};

}  // namespace core
}  // namespace lazo
