// ATmega328P implementation of hal/hal.hpp (Arduino UNO, 16 MHz).
//
// Sampling: Timer1 CTC at exactly 10 Hz starts the A2 conversions from its compare-A interrupt,
// so the sampling instant does not depend on what the main loop is doing. The ADC interrupt
// converts A2 board::kOutputConversions times in a row, averages them, converts A1 and hands
// both results to the main loop.
//
// The guard window: 1 ms before each instant the compare-B interrupt masks the UART interrupts
// and stops the main loop's background work, so the CPU is asleep, with nothing else pending,
// when compare A fires: its latency is the same every time (sampling 0 cycles off the grid),
// whatever arrives on the UART. The masks come off when the sample is ready; the UART holds the
// at most two bytes that arrive meanwhile.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

#include "firmware/core/board.hpp"
#include "firmware/core/ring_buffer.hpp"
#include "hal/avr/reset_cause.hpp"
#include "hal/hal.hpp"

namespace lazo {
namespace hal {

namespace {

constexpr uint16_t kTimer1Top = F_CPU / 64 / 1000 * board::kSamplePeriodMs - 1;  // 24999
static_assert(F_CPU / 64 % 1000 == 0, "the sample period is a whole number of timer ticks");
static_assert(F_CPU == board::kCpuHz, "the board's clock");
constexpr uint16_t kGuardTicks = F_CPU / 64 / 1000;           // 1 ms at 250 kHz
constexpr uint16_t kUbrr = F_CPU / 8 / board::kUartBaud - 1;  // 207 with U2X0: 9615 baud, +0.16 %

core::RingBuffer<kUartTxQueueBytes> txQueue;
core::RingBuffer<kUartRxQueueBytes> rxQueue;

// The ADC interrupt counts completed samples in 16 bits (cheap in an ISR); the main loop extends
// the count to the 32-bit tick. The first compare, 100 ms after init, is tick 0. A sample's two
// results are rewritten 100 ms later only, long after the loop has copied them.
volatile uint16_t samplesDone;
volatile uint16_t readyOutput;
uint16_t outputSum;         // the A2 burst so far (ADC interrupt only)
uint8_t outputConversions;  // conversions in it
volatile uint16_t readyPotentiometer;
volatile bool guard;  // from compare B to the sample's last conversion
volatile uint16_t rxErrors;
uint16_t samplesTaken;
uint32_t samplesSeen;  // tick + 1 of the last sample handed out (zero at start: no .data)

// Kept over a warm reset: not cleared by the C runtime. The UNO's Optiboot touches RAM only at
// its two ends (its stack at the top, a page buffer at 0x100 while it programs), never .noinit.
uint8_t retained[kRetainedBytes] __attribute__((section(".noinit")));
uint8_t resetFlags __attribute__((section(".noinit")));
// Written by the watchdog's interrupt, half-way to its reset: the reset that follows is the
// watchdog's even when a bootloader clears MCUSR. Two bytes: RAM's garbage after a power-on
// matches one time in 65,536.
constexpr uint16_t kWatchdogMark = 0xD06D;
volatile uint16_t watchdogMark __attribute__((section(".noinit")));
uint16_t supplyMv;

uint16_t convertPolled() {
  ADCSRA |= _BV(ADSC);
  while (ADCSRA & _BV(ADSC)) {
  }
  return ADC;
}

// AVcc against the 1.1 V bandgap, before the ADC interrupt is on: the reference takes some
// conversions to settle after the mux switches to it (datasheet 24.5.2), then four are averaged.
uint16_t measureSupply() {
  ADMUX = _BV(REFS0) | board::kBandgapAdcChannel;
  for (uint8_t i = 0; i < 4; ++i) convertPolled();
  uint16_t sum = 0;
  for (uint8_t i = 0; i < 4; ++i) sum = uint16_t(sum + convertPolled());
  return board::supplyMillivoltsFromBandgap(uint16_t((sum + 2) / 4));
}

void startConversion(uint8_t channel) {
  ADMUX = _BV(REFS0) | channel;  // AVCC reference: ratiometric with the PWM high level
  ADCSRA |= _BV(ADSC);
}

}  // namespace

void init() {
  // PWM: Timer0 fast PWM on OC0A (pin 6), prescaler 64: 976.5625 Hz, the UNO's analogWrite rate.
  static_assert(board::kPwmPrescaler == 64, "CS01 | CS00");
  DDRD |= _BV(DDD6);
  TCCR0A = _BV(WGM01) | _BV(WGM00);
  TCCR0B = _BV(CS01) | _BV(CS00);
  OCR0A = 0;

  // Switch on pin 7: plain input, the circuit drives it (as the seed's pinMode(INPUT)).
  DDRD &= uint8_t(~_BV(DDD7));

  // ADC: 125 kHz clock (prescaler 128), interrupt on completion; digital inputs of A1, A2 off.
  static_assert(board::kOutputAdcChannel == 2 && board::kPotentiometerAdcChannel == 1, "ADC2D");
  DIDR0 = _BV(ADC1D) | _BV(ADC2D);
  ADCSRA = _BV(ADEN) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);
  supplyMv = measureSupply();
  ADMUX = _BV(REFS0) | board::kOutputAdcChannel;
  // Writing ADIF clears the flag of the last polled conversion on the UNO (simavr 1.6 cannot:
  // see the end of this function).
  ADCSRA = _BV(ADEN) | _BV(ADIE) | _BV(ADIF) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);

  // UART0 9600 8N1, both directions, receive interrupt on. U2X0 before the baud rate register,
  // which simavr reads to time the UART (and the UNO does not care about the order).
  UCSR0A = _BV(U2X0);
  UBRR0 = kUbrr;
  UCSR0B = _BV(TXEN0) | _BV(RXEN0) | _BV(RXCIE0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);

  // Sample tick: Timer1 CTC, prescaler 64; the first compare comes one period after start.
  // Compare B opens the guard window 1 ms before each compare A.
  OCR1A = kTimer1Top;
  OCR1B = kTimer1Top - kGuardTicks;
  TCCR1A = 0;
  TCCR1B = _BV(WGM12) | _BV(CS11) | _BV(CS10);
  TIMSK1 = _BV(OCIE1A) | _BV(OCIE1B);

  // Interrupt and system reset mode: two 250-ms timeouts, the interrupt (the mark) then the reset.
  static_assert(board::kWatchdogTimeoutMs == 2 * 250, "WDTO_250MS, twice");
  wdt_enable(WDTO_250MS);
  WDTCSR |= _BV(WDIE);
  set_sleep_mode(SLEEP_MODE_IDLE);
  sei();
  // simavr 1.6 keeps ADIF set and runs the ADC interrupt once here, which counts a sample that is
  // none (the first real one comes 100 ms from now): it is dropped. On the UNO nothing is pending.
  __asm__ __volatile__("nop");
  cli();
  samplesTaken = samplesDone;
  sei();
}

bool waitForWork(Sample& sample) {
  bool wokeOutsideGuard = false;
  for (;;) {
    cli();
    const uint16_t done = samplesDone;
    if (done != samplesTaken) {
      sample.outputCounts = readyOutput;
      sample.potentiometer = readyPotentiometer;
      sei();
      samplesSeen += uint16_t(done - samplesTaken);  // > 1 when the loop missed samples
      samplesTaken = done;
      sample.tick = samplesSeen - 1;
      return true;
    }
    if (wokeOutsideGuard) {
      sei();
      return false;  // an interrupt may have brought bytes or transmit room
    }
    sleep_enable();
    sei();  // the instruction after sei runs before any interrupt: no lost wake-up
    sleep_cpu();
    sleep_disable();
    wokeOutsideGuard = !guard;
  }
}

void writePwm(uint8_t counts) {
  // 0 and 255 as plain pin levels: fast PWM gives a 1/256 spike at 0 (and simavr 1.6 gives 0 %
  // at 255). PORTD is written only when the pin leaves PWM or changes level: every write
  // re-drives the pin.
  constexpr uint8_t kConnected = _BV(COM0A1) | _BV(WGM01) | _BV(WGM00);
  constexpr uint8_t kDisconnected = _BV(WGM01) | _BV(WGM00);
  if (counts != 0 && counts != 255) {
    OCR0A = counts;
    TCCR0A = kConnected;
    return;
  }
  const uint8_t level = counts & _BV(PORTD6);  // counts is 0 or 255 here: no branch
  if (TCCR0A != kDisconnected || uint8_t(PORTD & _BV(PORTD6)) != level) {
    TCCR0A = kDisconnected;
    PORTD = uint8_t((PORTD & ~_BV(PORTD6)) | level);
  }
}

bool readModeSwitch() {
  return PIND & _BV(PIND7);
}

bool uartTryWrite(const char* data, uint8_t length) {
  if (!txQueue.tryPush(data, length)) return false;
  cli();                              // compare B also writes UCSR0B
  if (!guard) UCSR0B |= _BV(UDRIE0);  // in the guard window the sample's ISR turns it on
  sei();
  return true;
}

uint8_t uartTxSpace() {
  return txQueue.space();
}

bool inGuardWindow() {
  return guard;
}

bool uartTryRead(char& byte) {
  if (rxQueue.empty()) return false;
  byte = rxQueue.pop();
  return true;
}

uint16_t uartRxErrors() {
  cli();
  const uint16_t n = rxErrors;
  sei();
  return n;
}

void kickWatchdog() {
  wdt_reset();
  // The interrupt ran and the loop recovered before the reset: arm it again, forget the mark.
  if (!(WDTCSR & _BV(WDIE))) {
    watchdogMark = 0;
    WDTCSR |= _BV(WDIE);
  }
}

ResetCause resetCause() {
  return resetCauseOf(resetFlags);
}

uint16_t supplyMillivolts() {
  return supplyMv;
}

uint8_t* retainedRam() {
  return retained;
}

uint8_t eepromRead(uint16_t address) {
  EEAR = address;
  EECR |= _BV(EERE);
  return EEDR;
}

bool eepromBusy() {
  return EECR & _BV(EEPE);
}

void eepromWrite(uint16_t address, uint8_t value) {
  EEAR = address;
  EEDR = value;
  cli();  // EEPE must follow EEMPE within four cycles
  EECR |= _BV(EEMPE);
  EECR |= _BV(EEPE);
  sei();
}

}  // namespace hal
}  // namespace lazo

using namespace lazo::hal;

// After a watchdog reset the watchdog stays on at 15 ms: turn it off before the C runtime starts,
// keeping the reset flags for resetCause() (MCUSR must be cleared for WDE to clear), and the
// watchdog's own mark as its flag (Optiboot leaves MCUSR = 0).
extern "C" void saveResetFlagsEarly() __attribute__((naked, used, section(".init3")));
extern "C" void saveResetFlagsEarly() {
  resetFlags = MCUSR;
  MCUSR = 0;
  wdt_disable();
  if (watchdogMark == kWatchdogMark) resetFlags |= _BV(WDRF);
  watchdogMark = 0;
}

ISR(WDT_vect) {
  watchdogMark = kWatchdogMark;
}

ISR(TIMER1_COMPB_vect) {
  guard = true;
  UCSR0B &= uint8_t(~(_BV(RXCIE0) | _BV(UDRIE0)));
}

ISR(TIMER1_COMPA_vect) {
  startConversion(lazo::board::kOutputAdcChannel);
}

ISR(ADC_vect) {
  if ((ADMUX & 0x0f) == lazo::board::kOutputAdcChannel) {
    // The A2 burst: the next conversion at once, then the average, rounded, and A1.
    outputSum = uint16_t(outputSum + ADC);
    if (++outputConversions < lazo::board::kOutputConversions) {
      ADCSRA |= _BV(ADSC);
      return;
    }
    readyOutput = lazo::board::burstMean(outputSum);
    outputSum = 0;
    outputConversions = 0;
    startConversion(lazo::board::kPotentiometerAdcChannel);
  } else {
    readyPotentiometer = ADC;
    samplesDone = uint16_t(samplesDone + 1);
    guard = false;
    UCSR0B |= uint8_t(_BV(RXCIE0) | (txQueue.empty() ? 0 : _BV(UDRIE0)));
  }
}

ISR(USART_RX_vect) {
  const uint8_t status = UCSR0A;
  const char c = char(UDR0);
  if ((status & (_BV(FE0) | _BV(DOR0))) || !rxQueue.tryPush(c)) {
    rxErrors = uint16_t(rxErrors + 1);
  }
}

// Lines are queued right after a sample and within the line budget (core/application.hpp), so
// the queue is empty before the next guard window.
ISR(USART_UDRE_vect) {
  if (txQueue.empty()) {
    UCSR0B &= uint8_t(~_BV(UDRIE0));
  } else {
    UDR0 = txQueue.pop();
  }
}
