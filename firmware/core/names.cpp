#include "names.hpp"

namespace lazo {
namespace core {

const char kControllerKindWords[] LAZO_FLASH = "pi\0state-feedback";
const char kAntiWindupWords[] LAZO_FLASH = "none\0clamp-state\0conditional";
const char kReferenceSourceWords[] LAZO_FLASH = "switch\0square\0pot\0fixed";
const char kTelemetryFormatWords[] LAZO_FLASH = "plain\0checked";
const char kLoopModeWords[] LAZO_FLASH = "auto\0manual";
const char kResetCauseWords[] LAZO_FLASH = "power-on\0external\0brown-out\0watchdog\0unknown";

const char* nameAt(const char* p, uint8_t index) {
  for (uint8_t i = 0; i < index; ++i) {
    while (hal::flashByte(p++) != '\0') {
    }
  }
  return p;
}

int8_t findName(const char* names, uint8_t count, const char* text, uint8_t length) {
  const char* name = names;
  for (uint8_t i = 0; i < count; ++i) {
    uint8_t j = 0;
    // A NUL in the text would match the name's end and walk on past it (past the table, for the
    // last name): stop there.
    while (j < length && text[j] != '\0' && hal::flashByte(name + j) == text[j]) ++j;
    if (j == length && hal::flashByte(name + j) == '\0') return int8_t(i);
    name = nameAt(name, 1);
  }
  return -1;
}

void copyFromFlash(void* to, const void* from, uint8_t size) {
  char* out = static_cast<char*>(to);
  const char* in = static_cast<const char*>(from);
  for (uint8_t i = 0; i < size; ++i) out[i] = hal::flashByte(in + i);
}

}  // namespace core
}  // namespace lazo
