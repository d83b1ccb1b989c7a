#pragma once
/// The one vocabulary of the controller record: the words the firmware's command channel takes
/// and prints, and the host's options and reports use (host/record/record_json.hpp). Each table
/// lists its names in the enum's order, packed one after the other and ended by '\0', in program
/// memory on the AVR (read through hal::flashByte()).
#include <stdint.h>

#include "controller_kinds.hpp"
#include "hal/hal.hpp"

namespace lazo {
namespace core {

struct NameTable {
  const char* names;
  uint8_t count;
};

extern const char kControllerKindWords[] LAZO_FLASH;   // "pi" "state-feedback"
extern const char kAntiWindupWords[] LAZO_FLASH;       // "none" "clamp-state" "conditional"
extern const char kReferenceSourceWords[] LAZO_FLASH;  // "switch" "square" "pot" "fixed"
extern const char kTelemetryFormatWords[] LAZO_FLASH;  // "plain" "checked"
extern const char kLoopModeWords[] LAZO_FLASH;         // "auto" "manual"
extern const char kResetCauseWords[] LAZO_FLASH;       // "power-on" "external" "brown-out" ...

constexpr NameTable kControllerKindNames{kControllerKindWords, 2};
constexpr NameTable kAntiWindupNames{kAntiWindupWords, 3};
constexpr NameTable kReferenceSourceNames{kReferenceSourceWords, 4};
constexpr NameTable kTelemetryFormatNames{kTelemetryFormatWords, 2};
constexpr NameTable kLoopModeNames{kLoopModeWords, 2};
constexpr NameTable kResetCauseNames{kResetCauseWords, 5};

/// The first byte of name `index` (in program memory on the AVR).
const char* nameAt(const char* names, uint8_t index);
inline const char* nameAt(NameTable table, uint8_t index) {
  return nameAt(table.names, index);
}
/// The index of the name equal to text[0..length) among the first `count`, or -1.
int8_t findName(const char* names, uint8_t count, const char* text, uint8_t length);
inline int8_t findName(NameTable table, const char* text, uint8_t length) {
  return findName(table.names, table.count, text, length);
}

/// Copies `size` bytes of a constant in program memory (LAZO_FLASH) into RAM.
void copyFromFlash(void* to, const void* from, uint8_t size);

}  // namespace core
}  // namespace lazo
