#pragma once
/// Observer-based state feedback on the RC ladder, in fixed point: a current Kalman
/// estimator of z = [v1, v2, d] (d: a disturbance at the plant's input, which gives the integral
/// action) and an LQR with reference feed-forward, split like the PI so that the ADC-to-PWM path
/// is two multiplies:
///   output phase  u_req(k) = P(k) + Kr r(k) - gy y(k)         -> PWM count, written at once
///   update phase  z^(k) = z^-(k) + M (y(k) - v2^-(k))          (after the PWM write)
///                 z^-(k+1) = z^ + (A - I) x^ + B (u_applied + d^)   (x = [v1, v2], d constant)
///                 P(k+1) = p . z^-(k+1)
/// The observer sees the applied input (after clamping and quantisation): no windup, d^ included.
/// d^ (time constant 2.4 s) takes no correction through an edge of the reference (its bang and
/// 3 s of its tail), where the innovation is mostly a corner's model error. The design
/// is made on the host (host/control, `lazo design --controller state-feedback`) and converted to
/// these constants by host/record.
///
/// Units: the UNO's converter steps, 1 LSB = 5 V / 1024, so the law is ratiometric; the ADC code n
/// stands for the middle of its bin, n + 0.5 LSB; PWM count c gives 0 (c = 0), 4 (c + 1) (1..254)
/// or 1024 LSB (255), the UNO's (c + 1)/256 duty.
// clang-format off
///   quantity        format                         range used (nominal design)
///   z^-, z^         int32, LSB x 2^16 (Q16)        v 0..1024 (clamped to +-4096), d +-2 LSB
///                                                  unloaded (clamped to +-512 LSB: 2.5 V)
///   P, u_req        int32, LSB x 2^8 (Q8)          -30000..+32000 LSB
///   aMinusI[4]      int16, Q14 (+-2)               A - I = [[-0.187, 0.092], [0.091, -0.097]]
///   b[2]            int16, Q15 (+-1)               [0.096, 0.005]
///   m[2]            int16, Q15 (+-1)               [0.464, 0.9996]
///   md              int16, Q15 (+-1)               0.808 (d's time constant 2.4 s)
///   p[3]            int16, Q10 (+-32)              [-8.40, 4.69, -1.00]
///   kr              int16, Q8, LSB per SignalQ1    Kr x 1024/2046 = 22.2
///   gy              int16, Q8, LSB per half LSB    gy / 2 = 19.8
// clang-format on
/// Products are 16 x 32 bits (mulShift: on the AVR eight 8 x 8 multiplies), floor(c v / 2^16)
/// exact, then shifted to the result's format: exact for shifts of 16 and more, within
/// 2^(16 - shift) - 1 units below (3 units of Q16 at most, 5e-5 LSB).
#include <stdint.h>

#include "reference.hpp"
#include "signal_format.hpp"

namespace lazo {
namespace core {

struct StateFeedbackConstants {
  int16_t aMinusI[4];  ///< Q14: a11 - 1, a12, a21, a22 - 1 of the ZOH plant at Ts
  int16_t b[2];        ///< Q15
  int16_t m[2];        ///< Q15: correction of v1, v2 per LSB of innovation
  int16_t md;          ///< Q15: correction of d
  int16_t p[3];        ///< Q10: P = p . z^-
  int16_t kr;          ///< Q8: LSB of u per SignalQ1 of reference
  int16_t gy;          ///< Q8: LSB of u per half LSB of output (2 n + 1 for ADC code n)
};
static_assert(sizeof(StateFeedbackConstants) == 28, "no padding");

/// floor(c v / 2^16), exact: on the AVR eight hardware 8 x 8 multiplies in assembly (about 50
/// cycles; the two libgcc 16 x 16 -> 32 calls it replaces took 170 with their register saves),
/// elsewhere this portable form, which is also the AVR version's reference
/// (tests/avr/mul_high_check.cpp runs both on the simulated ATmega328P).
int32_t mulHigh(int16_t c, int32_t v);
inline int32_t mulHighPortable(int16_t c, int32_t v) {
  const int32_t high = int32_t(c) * int16_t(v >> 16);
  const int32_t low = int32_t(c) * int32_t(uint16_t(v));  // |c| x 65535 < 2^31
  return high + (low >> 16);
}

/// (c x v) >> kShift, 14 <= kShift <= 24, from the exact floor(c v / 2^16) and constant shifts
/// to the result's format (no loop); |v| < 2^30. Below a shift of 16 the result's lowest
/// 16 - kShift bits are zero.
template <uint8_t kShift>
inline int32_t mulShift(int16_t c, int32_t v) {
  static_assert(kShift >= 14 && kShift <= 24, "the formats of the state feedback");
  const int32_t r = mulHigh(c, v);
  return kShift < 16 ? int32_t(uint32_t(r) << (16 - kShift)) : r >> (kShift - 16);
}

/// The input the plant sees for a PWM count, LSB x 2^16.
inline int32_t pwmToLsbQ16(uint8_t counts) {
  return counts == 0 ? 0 : int32_t(counts == 255 ? 1024 : 4 * (int16_t(counts) + 1)) << 16;
}

/// The rest of the integral action at an edge of the reference (StateFeedback::update): a step
/// of kEdgeStepVolts or more (an edge, reference.hpp) starts it; it lasts while the
/// count written is at a limit, then kIntegralRestSamples samples more (3 s: the tails of the
/// +-20 % corners' edges, `lazo hil --table --adc-noise 2 --noise-seeds 10`).
constexpr int16_t kIntegralRestStepQ1 = voltsToSignalQ1(kEdgeStepVolts);
constexpr uint8_t kIntegralRestSamples = 30;

class StateFeedback {
 public:
  /// The constants are read where they are (the live settings); lo..hi: PWM limits.
  void configure(const StateFeedbackConstants* constants, uint8_t lo, uint8_t hi) {
    k_ = constants;
    lo_ = lo;
    hi_ = hi;
  }

  /// Output phase: the PWM count for this sample's reference (SignalQ1) and ADC code.
  uint8_t output(int16_t referenceQ1, uint16_t adc);
  /// Update phase: correction with this sample's output, prediction with the count written.
  void update(int16_t referenceQ1);
  /// Instead of output() when another law (or manual mode) drives the plant: the estimate follows
  /// it with this sample's ADC code and the count written.
  void observe(uint16_t adc, uint8_t pwm) {
    yHalf_ = int16_t(2 * adc + 1);
    pwm_ = pwm;
  }
  /// Start (a boot, a warm reset, a switch from another law or from manual mode, a cleared
  /// fault): v1 = v2 = the measured output, under the count in use; the disturbance that holds
  /// the plant at rest there, or none in mid-edge (see state_feedback.cpp).
  void restart(uint16_t adc, uint8_t pwm);

  const int32_t* estimate() const { return z_; }  ///< z^- (after update) or z^ , LSB Q16

 private:
  void prepare();

  const StateFeedbackConstants* k_ = nullptr;
  int32_t z_[3] = {};  // v1, v2, d
  int32_t p_ = 0;
  int16_t yHalf_ = 0;            // 2 n + 1 of the last output()
  uint8_t pwm_ = 0;              // the count of the last output()
  int16_t lastReferenceQ1_ = 0;  // the reference of the last update()
  uint8_t integralRest_ = 0;     // samples left in which d takes no correction
  uint8_t lo_ = 0, hi_ = 0;      // configure() sets them; zero: the instance needs no .data
};

}  // namespace core
}  // namespace lazo
