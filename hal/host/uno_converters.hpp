#pragma once
/// The UNO's converters as the plant sees them; shared by the host-native board and the simavr
/// harness so that both present the same numbers to the firmware.
#include <stdint.h>

#include "firmware/core/board.hpp"

namespace lazo {
namespace hal {
namespace host {

constexpr double kSupplyVolts = board::kSupplyVolts;  ///< AVCC = AREF = PWM high level

/// ATmega328P ADC: code = floor(V * 1024 / Vref), clamped to 0..1023 (datasheet 24.7); Vref is
/// AVcc, the supply.
uint16_t adcCode(double volts, double supplyVolts = kSupplyVolts);

/// Mean pin voltage for a PWM command as hal/avr drives it: 0 and 255 are constant levels,
/// otherwise Timer0 fast PWM with duty (counts + 1) / 256 of the supply.
double pwmMeanVolts(uint8_t counts, double supplyVolts = kSupplyVolts);

/// The code of the 1.1 V bandgap converted against AVcc (board::supplyMillivoltsFromBandgap).
uint16_t bandgapCode(double supplyVolts);

/// The supply a simulated board may have: USB's 4.75..5.25 V and some margin.
constexpr double kMinSupplyVolts = 4.5;
constexpr double kMaxSupplyVolts = 5.5;

/// High time of one fast-PWM period for a command, in CPU cycles of the 16 MHz clock (prescaler
/// 64, 256 steps): 0 for 0 counts, the whole period for 255.
uint32_t pwmHighCycles(uint8_t counts);
constexpr uint32_t kPwmPeriodCycles = board::kPwmPeriodCycles;

}  // namespace host
}  // namespace hal
}  // namespace lazo
