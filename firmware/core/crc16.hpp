#pragma once
/// CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection, no final XOR;
/// check value 0x29B1 for "123456789"): EEPROM slots, checked telemetry lines, the settings
/// command. Bitwise: 26 bytes of code, and none of the callers is on the ADC-to-PWM path.
#include <stddef.h>
#include <stdint.h>

namespace lazo {
namespace core {

constexpr uint16_t kCrc16Initial = 0xFFFF;

inline uint16_t crc16Update(uint16_t crc, uint8_t byte) {
  crc = uint16_t(crc ^ (uint16_t(byte) << 8));
  for (uint8_t bit = 0; bit < 8; ++bit) {
    crc = (crc & 0x8000) ? uint16_t((crc << 1) ^ 0x1021) : uint16_t(crc << 1);
  }
  return crc;
}

inline uint16_t crc16(const void* data, size_t length, uint16_t crc = kCrc16Initial) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < length; ++i) crc = crc16Update(crc, p[i]);
  return crc;
}

/// Fletcher-16: a cheap check (a few cycles a byte) for data rewritten every sample, where a CRC
/// would cost a thousand cycles; it tells retained RAM from the garbage of a power-on.
inline uint16_t fletcher16(const void* data, uint8_t length) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  uint8_t a = 0x5A, b = 0xA5;  // not zero: all-zero RAM does not check
  for (uint8_t i = 0; i < length; ++i) {
    // Sums modulo 255 in ones' complement: the carry out of a byte added back in (255 and 0
    // stand for the same residue), an add and an add-with-carry on the AVR.
    uint16_t t = uint16_t(a + p[i]);
    a = uint8_t(t + (t >> 8));
    t = uint16_t(b + a);
    b = uint8_t(t + (t >> 8));
  }
  return uint16_t((b << 8) | a);
}

}  // namespace core
}  // namespace lazo
