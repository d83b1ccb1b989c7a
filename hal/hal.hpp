#pragma once
/// The hardware the application needs, as free functions (one board-support interface, QP-style).
/// Exactly one implementation is linked: hal/avr (ATmega328P registers) or hal/host (simulated
/// board). No virtual calls; on the AVR, link-time optimisation inlines them.
#include <stdint.h>

namespace lazo {
namespace hal {

constexpr uint8_t kUartQueueBytes = 32;  ///< transmit queue: one telemetry line and then some
constexpr uint32_t kUartBaud = 9600;
constexpr uint16_t kWatchdogTimeoutMs = 500;

/// One sampling instant: the plant output (A2) converted at the tick, then the potentiometer (A1).
struct Sample {
  uint32_t tick;           ///< sample number since start, 100 ms apart; gaps mean missed samples
  uint16_t outputCounts;   ///< A2, 0..1023
  uint16_t potentiometer;  ///< A1, 0..1023
};

/// Sets up the clocks, ADC, PWM, UART, the switch input and the sample timer; PWM starts at 0.
void init();

/// Sleeps until the next sample is converted and returns it. Never returns without a sample.
Sample waitForSample();

/// Actuator on pin 6 (OC0A): 0 and 255 are constant low and high, as Arduino's analogWrite().
void writePwm(uint8_t counts);

/// Mode switch on pin 7: true when HIGH (potentiometer reference).
bool readModeSwitch();

/// Queues a whole line for interrupt-driven transmission at 9600 baud; false (nothing queued) when
/// it does not fit. Never waits.
bool uartTryWrite(const char* data, uint8_t length);

/// Restarts the watchdog (timeout 500 ms): the loop must come back at least every 5 samples.
void kickWatchdog();

}  // namespace hal
}  // namespace lazo
