#include "telemetry.hpp"

namespace lazo {
namespace core {

namespace {

// Integer division rounding half up; the caller keeps the numerator non-negative.
uint16_t divideRounded(uint32_t numerator, uint32_t denominator) {
  return static_cast<uint16_t>((numerator + denominator / 2) / denominator);
}

char* appendField(char* out, char name, uint16_t centivolts) {
  if (centivolts > 999) centivolts = 999;
  *out++ = name;
  *out++ = ':';
  *out++ = char('0' + centivolts / 100);
  *out++ = '.';
  *out++ = char('0' + (centivolts / 10) % 10);
  *out++ = char('0' + centivolts % 10);
  return out;
}

}  // namespace

uint16_t centivoltsFromSignalQ4(int16_t q4) {
  if (q4 < 0) return 0;
  return divideRounded(uint32_t(q4) * 500u, 1023u * 16u);
}

uint16_t centivoltsFromAdc(uint16_t counts) { return divideRounded(uint32_t(counts) * 500u, 1023u); }

uint16_t centivoltsFromPwm(uint8_t counts) { return divideRounded(uint32_t(counts) * 100u, 51u); }

uint8_t formatTelemetryLine(char* out, uint16_t rCentivolts, uint16_t yCentivolts,
                            uint16_t uCentivolts) {
  char* p = appendField(out, 'r', rCentivolts);
  *p++ = '\t';
  p = appendField(p, 'y', yCentivolts);
  *p++ = '\t';
  p = appendField(p, 'u', uCentivolts);
  *p++ = '\r';
  *p++ = '\n';
  return static_cast<uint8_t>(p - out);
}

}  // namespace core
}  // namespace lazo
