#pragma once
/// Incremental (velocity-form) PI/PID difference equation, one source for the firmware's
/// fixed-point loop, the host's predictions of it in double arithmetic (lazo design) and the
/// case studies.
///
///   u(k) = u(k-1) + g0 e(k) + g1 e(k-1) [+ g2 e(k-2)],   u clamped to [lo, hi]
///
/// The seed's PI (001, eq. 36) is g0 = K, g1 = -K z0; the seed's PID (000, item 6) is
/// g0 = A1, g1 = B1, g2 = C1. What is stored as u(k-1) is the anti-windup policy, chosen at run
/// time (the bench link switches it).
///
/// A sample is split in two phases (Astrom and Wittenmark's "compute output, then update state"):
/// output(e) needs one multiply, so the time from the ADC result to the actuator is short, and
/// update() prepares the terms of the past errors for the next sample. step() does both.
///
/// Bounds: the stored state never leaves [lo - margin, hi + margin], by default margin = hi - lo
/// (one output span), whatever the policy, so that no fault leaves the output at a limit longer
/// than one span takes to unwind. The seed's windup (AntiWindup::kNone) stays within that in its
/// experiment.
#include <stdint.h>

#include "controller_kinds.hpp"

namespace lazo {
namespace core {

/// Arithmetic of the firmware: SignalQ1 error, GainQ15 gains, StateQ16 state, PWM-count output.
/// Every sum below is bounded by the types: |g e| <= 2^15 * 2046 < 2^27, |state| < 2^25.
struct CountsArithmetic {
  using Sample = int16_t;
  using Gain = int16_t;
  using Accum = int32_t;
  using Output = int16_t;
  static Accum mul(Gain g, Sample e) { return int32_t(g) * e; }
  /// Floor to whole PWM counts (the high word), as the seed's float-to-int analogWrite()
  /// truncates.
  static Output toOutput(Accum a) { return static_cast<Output>(a >> 16); }
  static Accum fromOutput(Output o) { return static_cast<Accum>(uint32_t(int32_t(o)) << 16); }
  /// a clamped to [lo, hi] (whole counts), comparing high words only: a value above hi by less
  /// than one count also becomes hi.
  static Accum clamp(Accum a, Output lo, Output hi) {
    const Output high = toOutput(a);
    if (high < lo) return fromOutput(lo);
    if (high >= hi) return fromOutput(hi);
    return a;
  }
};

/// Arithmetic of the host: plain doubles in the caller's units.
struct RealArithmetic {
  using Sample = double;
  using Gain = double;
  using Accum = double;
  using Output = double;
  static Accum mul(Gain g, Sample e) { return g * e; }
  static Output toOutput(Accum a) { return a; }
  static Accum fromOutput(Output o) { return o; }
  static Accum clamp(Accum a, Output lo, Output hi) { return a < lo ? lo : (a > hi ? hi : a); }
};

template <class Arith, int kTaps>
class DifferenceEquation {
  static_assert(kTaps == 2 || kTaps == 3, "PI (2 taps) or PID (3 taps)");

 public:
  using Sample = typename Arith::Sample;
  using Gain = typename Arith::Gain;
  using Accum = typename Arith::Accum;
  using Output = typename Arith::Output;

  struct Gains {
    Gain g0;
    Gain g1;
    Gain g2;  ///< ignored for kTaps == 2
  };

  /// Zero gains and limits: configure() before use.
  constexpr DifferenceEquation() = default;
  /// lo < hi; the state stays within windupMargin of the limits. kConditional is a PI policy:
  /// a PID takes kClampState instead.
  DifferenceEquation(Gains gains, Output lo, Output hi, AntiWindup policy, Output windupMargin) {
    configure(gains, lo, hi, policy, windupMargin);
  }
  /// The margin is one output span.
  DifferenceEquation(Gains gains, Output lo, Output hi, AntiWindup policy = AntiWindup::kNone) {
    configure(gains, lo, hi, policy, hi - lo);
  }

  /// New constants; the state is kept (call restart() for a bumpless start).
  void configure(Gains gains, Output lo, Output hi, AntiWindup policy, Output windupMargin) {
    gains_ = gains;
    lo_ = lo;
    hi_ = hi;
    policy_ = kTaps == 2 || policy != AntiWindup::kConditional ? policy : AntiWindup::kClampState;
    // The state's bounds: the output range itself when the state is clamped to it (the margin is
    // used by the other policies only), so that output() clamps without asking the policy.
    const bool toLimits = policy_ == AntiWindup::kClampState;
    stateLo_ = toLimits ? lo : lo - windupMargin;
    stateHi_ = toLimits ? hi : hi + windupMargin;
  }

  /// Output phase: e(k) in, clamped u(k) out. Call update() before the next output().
  Output output(Sample e) {
    if (kTaps == 3) e2_ = e1_;
    e1_ = e;
    const Accum next = prepared_ + Arith::mul(gains_.g0, e);
    Output u;
    if (kTaps == 2 && policy_ == AntiWindup::kConditional) {
      // Positional PI C(z) = Kp + Ki z / (z - 1), Kp = -g1, Ki = g0 + g1 (the same C(z)):
      // u(k) = Kp e + I(k-1) + Ki e = g0 e + I(k-1); state_ is I.
      u = Arith::toOutput(next);
      saturation_ = u > hi_ ? 1 : (u < lo_ ? -1 : 0);
    } else {
      // Stored as computed and clamped in update(), off the ADC-to-PWM path: the state's bounds
      // lie on or beyond the output limits, so the clamped output is the same.
      state_ = next;
      u = Arith::toOutput(next);
    }
    return u < lo_ ? lo_ : (u > hi_ ? hi_ : u);
  }

  /// Update phase: prepares the past-error terms of the next output().
  void update() {
    if (kTaps == 2 && policy_ == AntiWindup::kConditional) {
      // Integrate only while the output is not saturated, or when the error drives it back.
      const Gain ki = static_cast<Gain>(gains_.g0 + gains_.g1);
      const bool deepens =
          (saturation_ > 0 && e1_ > Sample()) || (saturation_ < 0 && e1_ < Sample());
      if (!deepens) state_ = Arith::clamp(state_ + Arith::mul(ki, e1_), stateLo_, stateHi_);
    } else {
      state_ = Arith::clamp(state_, stateLo_, stateHi_);
    }
    prepare();
  }

  /// One whole sample: output(e), then update().
  Output step(Sample e) {
    const Output u = output(e);
    update();
    return u;
  }

  /// Bumpless start from output u with the error e of the last sample: the next output() gives
  /// u plus only the integral action of the new error when the error does not change.
  void restart(Output u, Sample e) {
    e1_ = e;
    e2_ = e;
    saturation_ = 0;
    state_ = Arith::fromOutput(u);
    // The positional form's integrator is what is left of u after the proportional part.
    if (kTaps == 2 && policy_ == AntiWindup::kConditional) {
      state_ = Arith::clamp(state_ - Arith::mul(gains_.g0, e), stateLo_, stateHi_);
    }
    prepare();
  }

  /// New gains from the next output() on; velocity form: no bump.
  void setGains(Gains gains) {
    gains_ = gains;
    prepare();
  }
  const Gains& gains() const { return gains_; }
  AntiWindup policy() const { return policy_; }

  /// Stored u(k-1) (the integrator of the positional form), in Accum units.
  Accum state() const { return state_; }

 private:
  void prepare() {
    if (kTaps == 2 && policy_ == AntiWindup::kConditional) {
      prepared_ = state_;
      return;
    }
    prepared_ = state_ + Arith::mul(gains_.g1, e1_);
    if (kTaps == 3) prepared_ += Arith::mul(gains_.g2, e2_);
  }

  Gains gains_{};
  Output lo_ = Output();
  Output hi_ = Output();
  Output stateLo_ = Output();
  Output stateHi_ = Output();
  AntiWindup policy_ = AntiWindup::kNone;
  Accum state_ = Accum();
  Accum prepared_ = Accum();  ///< state + the past-error products, for the next output()
  Sample e1_ = Sample();
  Sample e2_ = Sample();
  int8_t saturation_ = 0;  ///< kConditional: +1 above hi, -1 below lo at the last output()
};

}  // namespace core
}  // namespace lazo
