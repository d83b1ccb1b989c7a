#include "text_format.hpp"

namespace lazo {
namespace core {

__attribute__((noinline)) char* appendFlash(char* p, const char* text) {
  for (char c; (c = hal::flashByte(text++)) != '\0';) *p++ = c;
  return p;
}

char* appendName(char* p, NameTable table, uint8_t index) {
  return index < table.count ? appendFlash(p, nameAt(table, index)) : p;
}

char* appendUnsigned(char* p, uint32_t value, uint8_t decimals) {
  // Digits from the last one; at least one before the point.
  char digits[10];
  uint8_t n = 0;
  do {
    // In 16 bits once the value fits: libgcc's 32-bit division takes about 650 cycles a digit,
    // the 16-bit one about 200, and a reply line is formatted within the 1 ms of background
    // work before a sampling instant.
    if (value <= 0xFFFF) {
      const uint16_t v = uint16_t(value);
      digits[n++] = char('0' + v % 10);
      value = uint16_t(v / 10);
    } else {
      digits[n++] = char('0' + value % 10);
      value /= 10;
    }
  } while (value != 0 || n <= decimals);
  while (n > 0) {
    if (n == decimals) *p++ = '.';
    *p++ = digits[--n];
  }
  return p;
}

char* appendHex16(char* p, uint16_t value) {
  for (uint8_t shift = 16; shift != 0;) {
    shift = uint8_t(shift - 4);
    const uint8_t nibble = uint8_t((value >> shift) & 0xF);
    *p++ = char(nibble < 10 ? '0' + nibble : 'A' - 10 + nibble);
  }
  return p;
}

__attribute__((noinline)) char* appendLineEnd(char* p) {
  *p++ = '\r';
  *p++ = '\n';
  return p;
}

}  // namespace core
}  // namespace lazo
