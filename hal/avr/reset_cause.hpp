#pragma once
/// The reset cause from the flags MCUSR held at start, for both AVR HALs (bare metal and Arduino
/// core), which read them before anything clears them.
#include <avr/io.h>
#include <stdint.h>

#include "hal/hal.hpp"

namespace lazo {
namespace hal {

inline ResetCause resetCauseOf(uint8_t flags) {
  if (flags & _BV(PORF)) return ResetCause::kPowerOn;
  if (flags & _BV(WDRF)) return ResetCause::kWatchdog;
  if (flags & _BV(EXTRF)) return ResetCause::kExternal;
  if (flags & _BV(BORF)) return ResetCause::kBrownOut;
  return ResetCause::kUnknown;
}

}  // namespace hal
}  // namespace lazo
