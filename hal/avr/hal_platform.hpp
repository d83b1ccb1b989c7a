#pragma once
/// ATmega328P: constant tables live in program memory and are read with LPM. Also the Arduino
/// library's platform header (cmake/arduino_library.cmake puts it beside hal.hpp).
#include <avr/pgmspace.h>

#define LAZO_FLASH PROGMEM

namespace lazo {
namespace hal {
inline char flashByte(const char* p) {
  return static_cast<char>(pgm_read_byte(p));
}
/// A pointer stored in program memory.
inline const char* flashPointer(const char* const* p) {
  return reinterpret_cast<const char*>(pgm_read_word(p));
}
}  // namespace hal
}  // namespace lazo
