#include "telemetry.hpp"

#include "crc16.hpp"
#include "signal_format.hpp"
#include "text_format.hpp"

namespace lazo {
namespace core {

namespace {

// round(x * p / q) as (x * m + 2^(s - 1)) >> s with m = round(2^s p / q): no division on the
// AVR. Exact for the ranges used (exhaustive tests in tests/core/telemetry_test.cpp).
constexpr uint32_t scaleMultiplier(uint32_t p, uint32_t q, uint8_t shift) {
  return uint32_t((p * (1ull << shift) + q / 2) / q);
}
// The reference's span (0..2046 half counts) needs a 20-bit multiplier m: x m as one 16 x 16
// product with m's low word plus x times its high nibble in the high word (x m < 2^32, and
// x (m >> 16) < 2^16 for the reference's span: checked where it is used).
uint16_t scaleRoundedQ20(uint16_t x, uint32_t multiplierQ20) {
  const uint32_t product = uint32_t(x) * uint16_t(multiplierQ20) +
                           (uint32_t(uint16_t(x * uint16_t(multiplierQ20 >> 16))) << 16);
  return uint16_t(uint16_t((product + (1ul << 19)) >> 16) >> 4);
}
// ADC and PWM counts fit a 16-bit multiplier: one 16 x 16 -> 32 product and constant shifts,
// about 40 cycles where the 16 x 32 product takes 195.
template <uint8_t kShift>
uint16_t scaleRounded16(uint16_t x, uint16_t multiplier) {
  return static_cast<uint16_t>((uint32_t(x) * multiplier + (1ul << (kShift - 1))) >> kShift);
}

char* appendField(char* out, char name, uint16_t centivolts) {
  if (centivolts > 999) centivolts = 999;
  *out++ = name;
  *out++ = ':';
  // Digits by subtraction (at most 9 + 9 steps): the AVR has no divider, and the three divisions
  // this replaces cost about 1,500 cycles a line.
  char hundreds = '0';
  for (; centivolts >= 100; centivolts = uint16_t(centivolts - 100)) ++hundreds;
  uint8_t rest = uint8_t(centivolts);
  char tens = '0';
  for (; rest >= 10; rest = uint8_t(rest - 10)) ++tens;
  *out++ = hundreds;
  *out++ = '.';
  *out++ = tens;
  *out++ = char('0' + rest);
  return out;
}

}  // namespace

// Out of line: the telemetry line and the reply formatter both call it (inlined twice on the AVR).
__attribute__((noinline)) uint16_t centivoltsFromSignalQ1(int16_t q1) {
  if (q1 < 0) return 0;
  static_assert(2 * kAdcMaxCounts * (scaleMultiplier(250, 1023, 20) >> 16) < 65536,
                "the high part fits 16 bits");
  return scaleRoundedQ20(
      q1 > int16_t(2 * kAdcMaxCounts) ? uint16_t(2 * kAdcMaxCounts) : uint16_t(q1),
      scaleMultiplier(250, 1023, 20));
}

uint16_t centivoltsFromAdc(uint16_t counts) {
  static_assert(scaleMultiplier(500, 1023, 17) < 65536, "a 16-bit multiplier");
  return scaleRounded16<17>(counts, uint16_t(scaleMultiplier(500, 1023, 17)));
}

// Out of line, as centivoltsFromSignalQ1.
__attribute__((noinline)) uint16_t centivoltsFromPwm(uint8_t counts) {
  static_assert(scaleMultiplier(100, 51, 15) < 65536, "a 16-bit multiplier");
  return scaleRounded16<15>(counts, uint16_t(scaleMultiplier(100, 51, 15)));
}

namespace {

char* appendFields(char* out, uint16_t rCentivolts, uint16_t yCentivolts, uint16_t uCentivolts) {
  char* p = appendField(out, 'r', rCentivolts);
  *p++ = '\t';
  p = appendField(p, 'y', yCentivolts);
  *p++ = '\t';
  return appendField(p, 'u', uCentivolts);
}

}  // namespace

uint8_t formatTelemetryLine(char* out, uint16_t rCentivolts, uint16_t yCentivolts,
                            uint16_t uCentivolts) {
  char* p = appendFields(out, rCentivolts, yCentivolts, uCentivolts);
  *p++ = '\r';
  *p++ = '\n';
  return static_cast<uint8_t>(p - out);
}

uint8_t formatCheckedTelemetryLine(char* out, uint16_t rCentivolts, uint16_t yCentivolts,
                                   uint16_t uCentivolts, uint16_t sequence) {
  char* p = appendFields(out, rCentivolts, yCentivolts, uCentivolts);
  *p++ = '\t';
  *p++ = 'n';
  *p++ = ':';
  p = appendUnsigned(p, sequence);
  p = appendLineEnd(appendLineCheck(out, p));
  return static_cast<uint8_t>(p - out);
}

char* appendLineCheck(const char* line, char* end) {
  const uint16_t crc = crc16(line, size_t(end - line));
  *end++ = '\t';
  *end++ = 'c';
  *end++ = ':';
  return appendHex16(end, crc);
}

}  // namespace core
}  // namespace lazo
