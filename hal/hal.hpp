#pragma once
/// The hardware the application needs, as free functions (one board-support interface, QP-style).
/// Exactly one implementation is linked: hal/avr (ATmega328P registers) or hal/host (simulated
/// board); the platform header hal_platform.hpp of the same folder is found through the include
/// path chosen at build time (modm-style). No virtual calls; on the AVR, link-time optimisation
/// inlines them.
#include <stddef.h>
#include <stdint.h>

#include "hal_platform.hpp"  // LAZO_FLASH, flashByte(): constants kept in program memory

namespace lazo {
namespace hal {

constexpr uint8_t kUartTxQueueBytes = 64;  ///< a telemetry line and a reply line
constexpr uint8_t kUartRxQueueBytes = 16;  ///< drained by the loop between samples
/// RAM that survives a warm reset: the loop's state (10 B, rewritten every sample) from 0, the
/// live settings with their check (46 B, rewritten when they change) from kRetainedSettingsAt.
constexpr uint8_t kRetainedBytes = 62;
constexpr uint8_t kRetainedSettingsAt = 16;

/// One sampling instant: the plant output (A2) converted at the tick, then the potentiometer (A1).
struct Sample {
  uint32_t tick;           ///< samples since start, 100 ms apart; gaps are missed samples
  uint16_t outputCounts;   ///< A2, 0..1023
  uint16_t potentiometer;  ///< A1, 0..1023
};

/// Why the board (re)started, read before anything clears it. kUnknown: no flag was left, as
/// when a bootloader (the UNO's Optiboot) cleared MCUSR before the application started; the
/// application then tells a power-on from an external reset by its retained RAM.
enum class ResetCause : uint8_t { kPowerOn, kExternal, kBrownOut, kWatchdog, kUnknown };

/// Sets up the clocks, ADC, PWM, UART, the switch input, the sample timer and the watchdog; PWM
/// starts at 0.
void init();

/// Sleeps until the loop has work. Returns true with the next sample, or false for background
/// work (bytes received, room in the transmit queue). Background work is never offered in the
/// guard window before a sampling instant, so that the CPU sleeps through every instant and the
/// sampling stays on the grid whatever the UART does; background work must finish within
/// 1 ms (16,000 cycles).
bool waitForWork(Sample& sample);
/// True from the guard window's start until the sample is taken: background work that is still
/// running stops at the next item (a received byte, a reply line) and leaves the rest for the
/// next wake-up, so that it never runs into a sampling instant.
bool inGuardWindow();

/// Actuator on pin 6 (OC0A): 0 and 255 are constant low and high, as Arduino's analogWrite().
void writePwm(uint8_t counts);

/// Mode switch on pin 7: true when HIGH (potentiometer reference).
bool readModeSwitch();

/// Queues a whole line for interrupt-driven transmission; false (nothing queued) when it does
/// not fit. Never waits.
bool uartTryWrite(const char* data, uint8_t length);
/// Room in the transmit queue, bytes.
uint8_t uartTxSpace();
/// The next received byte, if any (false: none waiting).
bool uartTryRead(char& byte);
/// Bytes lost on reception (queue full, overrun, framing) since start; wraps.
uint16_t uartRxErrors();

/// Restarts the watchdog (timeout board::kWatchdogTimeoutMs).
void kickWatchdog();

/// The cause of the last reset: the reset flags (MCUSR) at start, kWatchdog also when the
/// watchdog's early-warning interrupt marked the reset as its own (MCUSR cleared by a bootloader).
ResetCause resetCause();

/// AVcc in mV, measured once in init() (board::supplyMillivoltsFromBandgap).
uint16_t supplyMillivolts();

/// kRetainedBytes of RAM that keep their contents over a watchdog or external reset (not over a
/// power cycle, when they hold garbage: check them).
uint8_t* retainedRam();

/// EEPROM (board::kEepromBytes): reads at once; a write takes about 3.4 ms on the UNO, during
/// which eepromBusy() is true and no other EEPROM access may start.
uint8_t eepromRead(uint16_t address);
bool eepromBusy();
void eepromWrite(uint16_t address, uint8_t value);

}  // namespace hal
}  // namespace lazo
