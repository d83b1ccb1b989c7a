#pragma once
/// Number and name formatting for the lines the firmware sends, without printf (avr-libc's
/// printf costs kilobytes) and in 16-bit arithmetic (the AVR's: none of this runs between the ADC
/// result and the PWM write). Each function appends at p and returns the new end; the caller's
/// buffer is sized for the longest line it writes.
#include <stdint.h>

#include "names.hpp"

namespace lazo {
namespace core {

/// A string kept in program memory (LAZO_FLASH).
char* appendFlash(char* p, const char* text);
/// Name `index` of the table; nothing for an index out of range.
char* appendName(char* p, NameTable table, uint8_t index);
/// value / 10^decimals with exactly `decimals` digits after the point (none for 0).
char* appendUnsigned(char* p, uint32_t value, uint8_t decimals = 0);
/// Four upper-case hexadecimal digits.
char* appendHex16(char* p, uint16_t value);
/// "\r\n".
char* appendLineEnd(char* p);

}  // namespace core
}  // namespace lazo
