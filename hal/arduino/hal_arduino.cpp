// Arduino-core implementation of hal/hal.hpp (Arduino UNO), for the lazo Arduino library: the
// same functions as the bare-metal HAL (hal/avr), written with the Arduino API the seed's sketch
// used: analogRead(), analogWrite(), digitalRead(), Serial, micros().
//
// Sampling: waitForWork() paces the 100-ms samples with micros() on a fixed grid (instant n at
// init + (n + 1) x 100 ms: no drift, since micros() counts crystal cycles) and then converts A2
// and A1 with analogRead(), as the seed did. The sampling instant follows micros()'s pacing and
// is not as exact as the bare-metal HAL's, where Timer1's compare interrupt starts the conversion
// 0 cycles off the grid: here it is best effort, within about 5 us of the grid (4.9 us at most in
// simavr, `lazo hil`), since micros() counts in 4-us steps and the Timer0 overflow interrupt of
// millis()/micros() and the Serial interrupts can delay the loop that watches it; and A1 is
// converted after A2 has finished (analogRead() waits ~112 us for each conversion).
//
// The guard window: within kGuardUs of a sampling instant no background work is offered; the
// loop spins on micros() until the instant, so that the UART's work never delays a sample.
// Outside it the CPU sleeps (idle mode) until the next interrupt: Timer0's overflow, every
// 1.024 ms, or the Serial port's.
//
// Serial: the Arduino core's interrupt-driven buffers (64 bytes each way); a line is queued only
// when it fits whole, so that Serial.write() never waits.
#include <Arduino.h>
#include <avr/eeprom.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

#include "firmware/core/board.hpp"
#include "hal/avr/reset_cause.hpp"
#include "hal/hal.hpp"

#if !defined(__AVR_ATmega328P__)
#error "lazo's Arduino HAL is written for the Arduino UNO (ATmega328P): choose Tools > Board > UNO"
#endif

namespace lazo {
namespace hal {

namespace {

static_assert(F_CPU == board::kCpuHz, "the board's clock");
static_assert(board::kOutputAdcChannel == 2 && board::kPotentiometerAdcChannel == 1, "A2, A1");
static_assert(board::kPwmPin == 6 && board::kSwitchPin == 7, "pins 6 and 7");
// Serial's ring buffer keeps one byte free: 63 bytes of kUartTxQueueBytes fit. uartTxSpace()
// reports the true room, so the application's line budget counts that byte as sent (1 byte of
// its 84 a period: conservative).
static_assert(SERIAL_TX_BUFFER_SIZE >= kUartTxQueueBytes, "a telemetry line and a reply line");

constexpr uint32_t kPeriodUs = board::kSamplePeriodUs;
/// Longer than a sleep (at most 1.024 ms, Timer0's overflow period), so that the CPU never sleeps
/// through an instant, and than the 1-ms budget of background work (hal.hpp), so that the work
/// offered outside the window ends before the instant.
constexpr int32_t kGuardUs = 1200;

uint32_t nextSampleUs;  // micros() of the next sampling instant
uint32_t nextTick;      // its sample number

// Kept over a warm reset: not cleared by the C runtime.
uint8_t retained[kRetainedBytes] __attribute__((section(".noinit")));
uint8_t resetFlags __attribute__((section(".noinit")));
// Written by the watchdog's interrupt, half-way to its reset (as in hal/avr): the reset that
// follows is the watchdog's even behind Optiboot, which clears MCUSR.
constexpr uint16_t kWatchdogMark = 0xD06D;
volatile uint16_t watchdogMark __attribute__((section(".noinit")));
uint16_t supplyMv;

// AVcc against the 1.1 V bandgap (analogRead() reaches only the pins' channels): four
// conversions for the reference to settle, four averaged.
uint16_t measureSupply() {
  ADMUX = _BV(REFS0) | board::kBandgapAdcChannel;
  uint16_t sum = 0;
  for (uint8_t i = 0; i < 8; ++i) {
    ADCSRA |= _BV(ADSC);
    while (ADCSRA & _BV(ADSC)) {
    }
    if (i >= 4) sum = uint16_t(sum + ADC);
  }
  return board::supplyMillivoltsFromBandgap(uint16_t((sum + 2) / 4));
}

}  // namespace

void init() {
  // PWM on pin 6: Timer0 fast PWM at 976.5625 Hz (the Arduino core's setting), starting at 0.
  pinMode(board::kPwmPin, OUTPUT);
  analogWrite(board::kPwmPin, 0);
  // Switch on pin 7: plain input, the circuit drives it (the seed's pinMode(INPUT)).
  pinMode(board::kSwitchPin, INPUT);
  // The ADC: the core's init() set the 125-kHz clock; AVCC reference, ratiometric with the PWM.
  analogReference(DEFAULT);
  supplyMv = measureSupply();
  Serial.begin(board::kUartBaud);  // 9600 8N1 (U2X, UBRR 207: 9615 baud, as the bare-metal HAL)

  // Interrupt and system reset mode: two 250-ms timeouts, the interrupt (the mark) then the reset.
  static_assert(board::kWatchdogTimeoutMs == 2 * 250, "WDTO_250MS, twice");
  wdt_enable(WDTO_250MS);
  WDTCSR |= _BV(WDIE);
  set_sleep_mode(SLEEP_MODE_IDLE);
  nextTick = 0;  // the first instant, tick 0, one period after init
  nextSampleUs = micros() + kPeriodUs;
}

bool waitForWork(Sample& sample) {
  bool woke = false;
  for (;;) {
    const int32_t ahead = int32_t(nextSampleUs - micros());  // wraps every 71 min: signed
    if (ahead <= 0) break;
    if (ahead > kGuardUs) {
      if (woke) return false;  // an interrupt may have brought bytes or transmit room
      sleep_mode();            // until the next interrupt: at most 1.024 ms (Timer0 overflow)
      woke = true;
    }
    // In the guard window: spin until the instant.
  }
  // A whole period late or more (the loop was busy): those samples were missed, and the tick
  // jumps over them, as with the bare-metal HAL.
  while (int32_t(micros() - nextSampleUs) >= int32_t(kPeriodUs)) {
    nextSampleUs += kPeriodUs;
    ++nextTick;
  }
  // The plant output from the instant on, averaged over the burst (as the bare-metal HAL does),
  // then the potentiometer, ~112 us a conversion later.
  uint16_t sum = 0;
  for (uint8_t i = 0; i < board::kOutputConversions; ++i) sum = uint16_t(sum + analogRead(A2));
  sample.outputCounts = board::burstMean(sum);
  sample.potentiometer = uint16_t(analogRead(A1));
  sample.tick = nextTick++;
  nextSampleUs += kPeriodUs;
  return true;
}

void writePwm(uint8_t counts) {
  analogWrite(board::kPwmPin, counts);  // 0 and 255: constant LOW and HIGH (no 1/256 spike)
}

bool readModeSwitch() {
  return digitalRead(board::kSwitchPin) == HIGH;
}

bool uartTryWrite(const char* data, uint8_t length) {
  if (Serial.availableForWrite() < int(length)) return false;  // never wait for room
  Serial.write(reinterpret_cast<const uint8_t*>(data), length);
  return true;
}

bool inGuardWindow() {
  return int32_t(nextSampleUs - micros()) <= kGuardUs;
}

uint8_t uartTxSpace() {
  const int room = Serial.availableForWrite();
  return uint8_t(room > 255 ? 255 : room);
}

bool uartTryRead(char& byte) {
  const int c = Serial.read();
  if (c < 0) return false;
  byte = char(c);
  return true;
}

uint16_t uartRxErrors() {
  // The Arduino core drops a byte silently when its receive buffer is full, and does not report
  // framing or overrun errors: nothing to count here (the bare-metal HAL counts them).
  return 0;
}

void kickWatchdog() {
  wdt_reset();
  if (!(WDTCSR & _BV(WDIE))) {  // the interrupt ran and the loop recovered: arm it again
    watchdogMark = 0;
    WDTCSR |= _BV(WDIE);
  }
}

ResetCause resetCause() {
  // On a UNO, Optiboot (before version 6) clears MCUSR before it starts the sketch: then no flag
  // is left but the watchdog's mark, and the cause is kUnknown otherwise (the application then
  // checks the retained RAM, whose check tells a warm reset from a power-up).
  return resetCauseOf(resetFlags);
}

uint16_t supplyMillivolts() {
  return supplyMv;
}

uint8_t* retainedRam() {
  return retained;
}

uint8_t eepromRead(uint16_t address) {
  return eeprom_read_byte(reinterpret_cast<const uint8_t*>(address));
}

bool eepromBusy() {
  return !eeprom_is_ready();
}

void eepromWrite(uint16_t address, uint8_t value) {
  // Starts the write and returns (avr-libc waits only for a write still in progress, which the
  // application never starts: it checks eepromBusy() first).
  eeprom_write_byte(reinterpret_cast<uint8_t*>(address), value);
}

}  // namespace hal
}  // namespace lazo

// After a watchdog reset the watchdog stays on at 15 ms: turn it off before the C runtime and the
// Arduino core start (setup() comes long after 15 ms), keeping the reset flags for resetCause()
// (MCUSR must be cleared for WDE to clear).
extern "C" void lazoSaveResetFlagsEarly() __attribute__((naked, used, section(".init3")));
extern "C" void lazoSaveResetFlagsEarly() {
  lazo::hal::resetFlags = MCUSR;
  MCUSR = 0;
  wdt_disable();
  if (lazo::hal::watchdogMark == lazo::hal::kWatchdogMark) lazo::hal::resetFlags |= _BV(WDRF);
  lazo::hal::watchdogMark = 0;
}

ISR(WDT_vect) {
  lazo::hal::watchdogMark = lazo::hal::kWatchdogMark;
}
