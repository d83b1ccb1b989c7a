// ATmega328P implementation of hal/hal.hpp (Arduino UNO, 16 MHz).
//
// Sampling: Timer1 CTC at exactly 10 Hz starts the A2 conversion from its interrupt, so the
// sampling instant does not depend on what the main loop is doing. The ADC interrupt then converts
// A1 and hands both results to the main loop, which sleeps in idle mode between samples.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

#include "firmware/core/ring_buffer.hpp"
#include "hal/hal.hpp"

namespace lazo {
namespace hal {

namespace {

constexpr uint8_t kOutputChannel = 2;                 // A2
constexpr uint8_t kPotentiometerChannel = 1;          // A1
constexpr uint16_t kTimer1Top = F_CPU / 64 / 10 - 1;  // 24999: 100 ms at 250 kHz
static_assert(F_CPU / 64 % 10 == 0, "the sample period is a whole number of timer ticks");
constexpr uint16_t kUbrr = F_CPU / 8 / kUartBaud - 1;  // 207 with U2X0: 9615 baud, +0.16 %

core::RingBuffer<kUartQueueBytes> txQueue;

// The ADC interrupt counts completed samples in 16 bits (cheap in an ISR); the main loop extends
// the count to the 32-bit tick. The first compare, 100 ms after init, is tick 0. A sample's two
// results are rewritten 100 ms later only, long after the loop has copied them.
volatile uint16_t samplesDone;
volatile uint16_t readyOutput;
volatile uint16_t readyPotentiometer;
uint16_t samplesTaken;
uint32_t tick = 0xffffffffu;

void startConversion(uint8_t channel) {
  ADMUX = _BV(REFS0) | channel;  // AVCC reference: ratiometric with the PWM high level
  ADCSRA |= _BV(ADSC);
}

}  // namespace

void init() {
  // PWM: Timer0 fast PWM on OC0A (pin 6), prescaler 64: 976.5625 Hz, the UNO's analogWrite rate.
  DDRD |= _BV(DDD6);
  TCCR0A = _BV(WGM01) | _BV(WGM00);
  TCCR0B = _BV(CS01) | _BV(CS00);
  OCR0A = 0;

  // Switch on pin 7: plain input, the circuit drives it (as the seed's pinMode(INPUT)).
  DDRD &= uint8_t(~_BV(DDD7));

  // ADC: 125 kHz clock (prescaler 128), interrupt on completion; digital inputs of A1, A2 off.
  DIDR0 = _BV(ADC1D) | _BV(ADC2D);
  ADMUX = _BV(REFS0) | kOutputChannel;
  ADCSRA = _BV(ADEN) | _BV(ADIE) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);

  // UART0 9600 8N1, transmit only.
  UBRR0 = kUbrr;
  UCSR0A = _BV(U2X0);
  UCSR0B = _BV(TXEN0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);

  // Sample tick: Timer1 CTC, prescaler 64; the first compare comes one period after start.
  OCR1A = kTimer1Top;
  TCCR1A = 0;
  TCCR1B = _BV(WGM12) | _BV(CS11) | _BV(CS10);
  TIMSK1 = _BV(OCIE1A);

  static_assert(kWatchdogTimeoutMs == 500, "WDTO_500MS");
  wdt_enable(WDTO_500MS);
  set_sleep_mode(SLEEP_MODE_IDLE);
  sei();
}

Sample waitForSample() {
  for (;;) {
    cli();
    const uint16_t done = samplesDone;
    if (done != samplesTaken) {
      Sample s{0, readyOutput, readyPotentiometer};
      sei();
      tick += uint16_t(done - samplesTaken);  // > 1 when the loop missed samples
      samplesTaken = done;
      s.tick = tick;
      return s;
    }
    sleep_enable();
    sei();  // the instruction after sei runs before any interrupt: no lost wake-up
    sleep_cpu();
    sleep_disable();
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
  const uint8_t level = counts ? _BV(PORTD6) : 0;
  if (TCCR0A != kDisconnected || (PORTD & _BV(PORTD6)) != level) {
    TCCR0A = kDisconnected;
    PORTD = uint8_t((PORTD & ~_BV(PORTD6)) | level);
  }
}

bool readModeSwitch() {
  return PIND & _BV(PIND7);
}

bool uartTryWrite(const char* data, uint8_t length) {
  if (!txQueue.tryPush(data, length)) return false;
  UCSR0B |= _BV(UDRIE0);
  return true;
}

void kickWatchdog() {
  wdt_reset();
}

}  // namespace hal
}  // namespace lazo

using namespace lazo::hal;

ISR(TIMER1_COMPA_vect) {
  startConversion(kOutputChannel);
}

ISR(ADC_vect) {
  if ((ADMUX & 0x0f) == kOutputChannel) {
    readyOutput = ADC;
    startConversion(kPotentiometerChannel);
  } else {
    readyPotentiometer = ADC;
    samplesDone = uint16_t(samplesDone + 1);
  }
}

// A line (23 bytes, 24 ms) is queued right after a sample and is sent long before the next one,
// so this interrupt never coincides with a sampling instant and adds no jitter.
ISR(USART_UDRE_vect) {
  if (txQueue.empty()) {
    UCSR0B &= uint8_t(~_BV(UDRIE0));
  } else {
    UDR0 = txQueue.pop();
  }
}
