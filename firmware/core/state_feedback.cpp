#include "state_feedback.hpp"

#include <stddef.h>

namespace lazo {
namespace core {

static_assert(offsetof(StateFeedbackConstants, md) == offsetof(StateFeedbackConstants, m) + 4,
              "md follows m[1]: the correction loop reads the three as one row");

namespace {
constexpr int32_t kStateBound = int32_t(4096) << 16;  // LSB Q16: far outside 0..1024
// The disturbance estimate: the ladder's DC gain is 1 whatever its parts, so a healthy plant
// needs a few LSB; a sensor that lies for an hour would push it towards a whole span, and the
// law would then hold u at a rail long after the sensor recovered. 256 LSB (1.25 V) is what
// the law may add or take away at most.
constexpr int32_t kDisturbanceBound = int32_t(256) << 16;

// Out of line: one copy for its uses.
__attribute__((noinline)) int32_t bounded(int32_t v, int32_t bound = kStateBound) {
  return v > bound ? bound : (v < -bound ? -bound : v);
}
}  // namespace

namespace {
// v >> shift (arithmetic) with whole-byte steps first: cheap on the AVR for any shift.
int32_t shiftRight(int32_t v, uint8_t shift) {
  if (shift >= 16) {
    v >>= 16;
    shift = uint8_t(shift - 16);
  }
  if (shift >= 8) {
    v >>= 8;
    shift = uint8_t(shift - 8);
  }
  while (shift-- > 0) v >>= 1;
  return v;
}
}  // namespace

int32_t mulShift(int16_t c, int32_t v, uint8_t shift) {
  const int32_t a = int32_t(c) * int16_t(v >> 16);      // the high half's product, x 2^16
  const int32_t b = int32_t(c) * int32_t(uint16_t(v));  // the low half's: |c| x 65535 < 2^31
  // (a 2^16 + b) >> shift, in two parts that each fit 32 bits (floor: within one unit).
  const int32_t high =
      shift >= 16 ? shiftRight(a, uint8_t(shift - 16)) : int32_t(uint32_t(a) << (16 - shift));
  return high + shiftRight(b, shift);
}

uint8_t StateFeedback::output(int16_t referenceQ1, uint16_t adc) {
  yHalf_ = int16_t(2 * adc + 1);
  const int32_t request = p_ + int32_t(k_->kr) * referenceQ1 - int32_t(k_->gy) * yHalf_;
  // Nearest PWM level: n = round(u / 4 LSB), count n - 1 (the UNO's duty is (c + 1)/256).
  const int32_t n = (request + (2 << 8)) >> 10;
  uint8_t c = n <= 1 ? 0 : (n >= 256 ? 255 : uint8_t(n - 1));
  if (c < lo_) c = lo_;
  if (c > hi_) c = hi_;
  pwm_ = c;
  return c;
}

void StateFeedback::update() {
  // Correction with the innovation of the output read at this sample: v1, v2 by m (Q15), d by md
  // (Q18, the next constant), then d bounded. Loops rather than unrolled products: this phase is
  // off the ADC-to-PWM path and the loops keep the image small.
  const int32_t innovation = (int32_t(yHalf_) << 15) - z_[1];
  // m[0], m[1], then md, read as one row of the constants (no padding: checked above).
  const int16_t* m =
      reinterpret_cast<const int16_t*>(k_) + offsetof(StateFeedbackConstants, m) / sizeof(int16_t);
  for (uint8_t i = 0; i < 2; ++i) z_[i] += mulShift(m[i], innovation, 15);
  z_[2] = bounded(z_[2] + mulShift(m[2], innovation, 18), kDisturbanceBound);
  // Prediction in delta form, x + (A - I) x + B (u + d): the small A - I keeps its precision.
  const int32_t input = pwmToLsbQ16(pwm_) + z_[2];
  int32_t next[2];
  for (uint8_t i = 0; i < 2; ++i) {
    const int16_t* a = &k_->aMinusI[2 * i];
    next[i] = bounded(z_[i] + (mulShift(a[0], z_[0], 14) + mulShift(a[1], z_[1], 14) +
                               mulShift(k_->b[i], input, 15)));
  }
  z_[0] = next[0];
  z_[1] = next[1];
  prepare();
}

void StateFeedback::restart(uint16_t adc, uint8_t pwm) {
  // At rest: v1 = v2 = y, and u + d = y (the ladder's DC gain is 1).
  const int32_t y = (int32_t(2 * adc + 1)) << 15;
  z_[0] = y;
  z_[1] = y;
  z_[2] = bounded(y - pwmToLsbQ16(pwm), kDisturbanceBound);
  pwm_ = pwm;
  prepare();
}

void StateFeedback::prepare() {
  int32_t p = 0;
  for (uint8_t i = 0; i < 3; ++i) p += mulShift(k_->p[i], z_[i], 18);
  p_ = p;
}

}  // namespace core
}  // namespace lazo
