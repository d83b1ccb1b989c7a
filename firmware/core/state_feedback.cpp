#include "state_feedback.hpp"

#include <stddef.h>

namespace lazo {
namespace core {

static_assert(offsetof(StateFeedbackConstants, md) == offsetof(StateFeedbackConstants, m) + 4,
              "md follows m[1]: the correction loop reads the three as one row");

namespace {
constexpr int32_t kStateBound = int32_t(4096) << 16;  // LSB Q16: far outside 0..1024
// The disturbance estimate: an unloaded ladder needs a few LSB, a load across C2 up to
// (1 - its DC gain) u (47 kOhm at the +20 % corner: 1.27 V at 2.5 V). It holds while u is at a
// limit (see update()), so a lying sensor, which drives u to a rail, does not wind it up; 512
// LSB (2.5 V) is what the law may add or take away at most.
constexpr int32_t kDisturbanceBound = int32_t(512) << 16;
// A restart's plant counts as at rest when its output is within this of the input's level: the
// PWM's 4-LSB steps and a few LSB of disturbance (LSB Q16).
constexpr int32_t kRestBand = int32_t(8) << 16;

// Out of line: one copy for its uses.
__attribute__((noinline)) int32_t bounded(int32_t v, int32_t bound = kStateBound) {
  return v > bound ? bound : (v < -bound ? -bound : v);
}
}  // namespace

#if defined(__AVR__)
int32_t mulHigh(int16_t c, int32_t v) {
  // The eight 8 x 8 partial products of c v at their byte positions; the signed ones (MULS,
  // MULSU) sign-extend through the upper bytes with the sign their C flag gives. Byte 0 of the
  // product takes no carry, byte 1 only passes its carry on: bytes 2..5 are floor(c v / 2^16).
  int32_t r;
  uint8_t byte1, sign, zero;
  asm("clr %[zero]\n\t"
      "clr %A[r]\n\t"
      "clr %B[r]\n\t"
      "movw %C[r], %A[r]\n\t"
      "mul %A[c], %A[v]\n\t"  // c0 v0 at byte 0
      "mov %[byte1], __zero_reg__\n\t"
      "mul %A[c], %B[v]\n\t"  // c0 v1 at byte 1
      "add %[byte1], __tmp_reg__\n\t"
      "adc %A[r], __zero_reg__\n\t"
      "adc %B[r], %[zero]\n\t"
      "adc %C[r], %[zero]\n\t"
      "adc %D[r], %[zero]\n\t"
      "mulsu %B[c], %A[v]\n\t"  // c1 v0 at byte 1, signed
      "sbc %[sign], %[sign]\n\t"
      "add %[byte1], __tmp_reg__\n\t"
      "adc %A[r], __zero_reg__\n\t"
      "adc %B[r], %[sign]\n\t"
      "adc %C[r], %[sign]\n\t"
      "adc %D[r], %[sign]\n\t"
      "mul %A[c], %C[v]\n\t"  // c0 v2 at byte 2
      "add %A[r], __tmp_reg__\n\t"
      "adc %B[r], __zero_reg__\n\t"
      "adc %C[r], %[zero]\n\t"
      "adc %D[r], %[zero]\n\t"
      "mulsu %B[c], %B[v]\n\t"  // c1 v1 at byte 2, signed
      "sbc %[sign], %[sign]\n\t"
      "add %A[r], __tmp_reg__\n\t"
      "adc %B[r], __zero_reg__\n\t"
      "adc %C[r], %[sign]\n\t"
      "adc %D[r], %[sign]\n\t"
      "mulsu %D[v], %A[c]\n\t"  // v3 c0 at byte 3, signed
      "sbc %[sign], %[sign]\n\t"
      "add %B[r], __tmp_reg__\n\t"
      "adc %C[r], __zero_reg__\n\t"
      "adc %D[r], %[sign]\n\t"
      "mulsu %B[c], %C[v]\n\t"  // c1 v2 at byte 3, signed
      "sbc %[sign], %[sign]\n\t"
      "add %B[r], __tmp_reg__\n\t"
      "adc %C[r], __zero_reg__\n\t"
      "adc %D[r], %[sign]\n\t"
      "muls %B[c], %D[v]\n\t"  // c1 v3 at byte 4, signed x signed
      "add %C[r], __tmp_reg__\n\t"
      "adc %D[r], __zero_reg__\n\t"
      "clr __zero_reg__"
      : [r] "=&r"(r), [byte1] "=&r"(byte1), [sign] "=&r"(sign), [zero] "=&r"(zero)
      : [c] "a"(c), [v] "a"(v));
  return r;
}
#else
int32_t mulHigh(int16_t c, int32_t v) {
  return mulHighPortable(c, v);
}
#endif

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

void StateFeedback::update(int16_t referenceQ1) {
  // The integral action rests through an edge of the reference (a step of kIntegralRestStepQ1 or
  // more, as one unsigned compare): over the bang and kIntegralRestSamples of the tail after it,
  // the innovation is mostly a corner's model error (its other time constants), which an estimate
  // fast enough for a load would take for a disturbance and carry past the edge. Outside an edge
  // d needs no anti-windup of its own: the prediction uses the count written, so the estimate
  // stays the plant's under saturation, and kDisturbanceBound limits it.
  const uint16_t step = uint16_t(referenceQ1 - lastReferenceQ1_ + (kIntegralRestStepQ1 - 1));
  lastReferenceQ1_ = referenceQ1;
  if (step > uint16_t(2 * kIntegralRestStepQ1 - 2)) integralRest_ = kIntegralRestSamples;
  // Correction with the innovation of the output read at this sample: v1, v2 and (outside a rest)
  // d by m and md (Q15, read as one row of the constants: no padding, checked above), then d
  // bounded. Loops rather than unrolled products: this phase is off the ADC-to-PWM path and the
  // loops keep the image small.
  const int32_t innovation = (int32_t(yHalf_) << 15) - z_[1];
  const int16_t* m =
      reinterpret_cast<const int16_t*>(k_) + offsetof(StateFeedbackConstants, m) / sizeof(int16_t);
  const uint8_t corrected = integralRest_ != 0 ? 2 : 3;
  for (uint8_t i = 0; i < corrected; ++i) z_[i] += mulShift<15>(m[i], innovation);
  z_[2] = bounded(z_[2], kDisturbanceBound);
  if (integralRest_ != 0 && pwm_ != lo_ && pwm_ != hi_) --integralRest_;
  // Prediction in delta form, x + (A - I) x + B (u + d): the small A - I keeps its precision.
  const int32_t input = pwmToLsbQ16(pwm_) + z_[2];
  int32_t next[2];
  for (uint8_t i = 0; i < 2; ++i) {
    const int16_t* a = &k_->aMinusI[2 * i];
    next[i] = bounded(z_[i] + (mulShift<14>(a[0], z_[0]) + mulShift<14>(a[1], z_[1]) +
                               mulShift<15>(k_->b[i], input)));
  }
  z_[0] = next[0];
  z_[1] = next[1];
  prepare();
}

void StateFeedback::restart(uint16_t adc, uint8_t pwm) {
  // v1 = v2 = y. A plant at rest (y within kRestBand of the input's level) has d = y - u, which
  // makes the start bumpless (a warm reset, a switch between edges). In mid-edge y - u is no
  // disturbance but the edge itself (u at a rail: up to 5 V): d = 0 there, since a ladder's DC
  // gain is 1 (a loaded plant's d the estimate finds within seconds once u leaves the rail).
  // (Taken as d, clamped to 1.25 V, it left an offset of 0.14 V that the estimate of d of then,
  // time constant 45 min, kept.) v1, wrong in mid-edge, the observer corrects within a second.
  const int32_t y = (int32_t(2 * adc + 1)) << 15;
  z_[0] = y;
  z_[1] = y;
  const int32_t atRest = y - pwmToLsbQ16(pwm);
  z_[2] = uint32_t(atRest + kRestBand) <= uint32_t(2 * kRestBand) ? atRest : 0;  // |atRest| <= band
  pwm_ = pwm;
  prepare();
}

void StateFeedback::prepare() {
  int32_t p = 0;
  for (uint8_t i = 0; i < 3; ++i) p += mulShift<18>(k_->p[i], z_[i]);
  p_ = p;
}

}  // namespace core
}  // namespace lazo
