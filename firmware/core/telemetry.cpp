#include "telemetry.hpp"

#include "crc16.hpp"
#include "text_format.hpp"

namespace lazo {
namespace core {

namespace {

// round(x * p / q) as (x * m + 2^19) >> 20 with m = round(2^20 p / q): no 32-bit division on the
// AVR. Exact for the ranges used (exhaustive tests in tests/core/telemetry_test.cpp).
constexpr uint32_t scaleQ20(uint32_t p, uint32_t q) {
  return uint32_t((p * (1ull << 20) + q / 2) / q);
}
__attribute__((noinline)) uint16_t scaleRounded(uint16_t x, uint32_t multiplierQ20) {
  return static_cast<uint16_t>((x * multiplierQ20 + (1ul << 19)) >> 20);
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

uint16_t centivoltsFromSignalQ1(int16_t q1) {
  if (q1 < 0) return 0;
  return scaleRounded(uint16_t(q1), scaleQ20(250, 1023));
}

uint16_t centivoltsFromAdc(uint16_t counts) {
  return scaleRounded(counts, scaleQ20(500, 1023));
}

uint16_t centivoltsFromPwm(uint8_t counts) {
  return scaleRounded(counts, scaleQ20(100, 51));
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
  const uint16_t crc = crc16(out, size_t(p - out));
  *p++ = '\t';
  *p++ = 'c';
  *p++ = ':';
  p = appendLineEnd(appendHex16(p, crc));
  return static_cast<uint8_t>(p - out);
}

}  // namespace core
}  // namespace lazo
