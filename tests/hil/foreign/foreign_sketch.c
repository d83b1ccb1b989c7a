/* A foreign image for the simulated bench (tests/hil/foreign_test.cpp): bare-metal C, no lazo
 * descriptor and no Arduino core, written so that its timing has a closed form.
 *   - every sample: converts A2 (ADSC polled: 13 ADC clocks at 125 kHz, 1,664 cycles; 25 clocks
 *     for the very first), then waits kLatencyLoops x 4 cycles (_delay_loop_2), runs a PI step in
 *     32-bit integers and writes the PWM (pin 6, Timer0 fast PWM; TCCR0A or OCR0A first): the
 *     control latency is the conversion + 10,000 cycles + the PI step;
 *   - prints "r:3.50\ty:1.23\tu:2.00\r\n" at 9600 baud through an interrupt-driven buffer;
 *   - TIMING_GRID=1: samples on Timer1's compare interrupt, CTC at exactly 100 ms;
 *     TIMING_GRID=0: after each sample a busy delay of 1,600,000 cycles (100 ms), so the period
 *     is 100 ms + the body (a delay(100) loop);
 *   - OUTPUT_CHANNEL=0: converts A0 instead of A2 (an image that never reads the plant's output);
 *   - DRIVE_PWM=0: pin 6 stays an input and the compare output disconnected (never drives it);
 *   - PWM_PIN9=1 (with TIMING_GRID=0): the PWM on pin 9 instead (OC1A, Timer1 8-bit phase correct
 *     as the Arduino core sets it, which simavr 1.6 does not simulate: duty OCR1A / 255).
 * The reference is the seed's square wave: 3.5 V for 60 samples, then 1 V for 60. */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>
#include <util/delay_basic.h>

#ifndef TIMING_GRID
#define TIMING_GRID 1
#endif
#ifndef OUTPUT_CHANNEL
#define OUTPUT_CHANNEL 2
#endif
#ifndef DRIVE_PWM
#define DRIVE_PWM 1
#endif
#ifndef PWM_PIN9
#define PWM_PIN9 0
#endif
#if PWM_PIN9 && TIMING_GRID
#error "PWM_PIN9 takes Timer1 from the grid: build it with TIMING_GRID=0"
#endif

enum { kLatencyLoops = 2500 }; /* 4 cycles a loop: 10,000 cycles, 625 us */

static volatile uint8_t tick;
static char tx[64];
static volatile uint8_t txHead, txTail;

ISR(TIMER1_COMPA_vect) {
  tick = 1;
}

ISR(USART_UDRE_vect) {
  if (txHead == txTail) {
    UCSR0B &= (uint8_t) ~(1 << UDRIE0);
    return;
  }
  UDR0 = tx[txTail];
  txTail = (uint8_t)((txTail + 1) & 63);
}

static void put(char c) {
  const uint8_t next = (uint8_t)((txHead + 1) & 63);
  while (next == txTail) {
  }
  tx[txHead] = c;
  cli();
  txHead = next;
  UCSR0B |= 1 << UDRIE0;
  sei();
}

/* "n:d.dd" of a value in hundredths of a volt. */
static void field(char name, uint16_t hundredths, char end) {
  put(name);
  put(':');
  put((char)('0' + hundredths / 100));
  put('.');
  put((char)('0' + hundredths / 10 % 10));
  put((char)('0' + hundredths % 10));
  if (end == '\n') put('\r');
  put(end);
}

static uint16_t convert(uint8_t channel) {
  ADMUX = (uint8_t)((1 << REFS0) | channel); /* AVcc reference */
  ADCSRA |= 1 << ADSC;
  while (ADCSRA & (1 << ADSC)) {
  }
  return ADC;
}

/* As Arduino's analogWrite: 0 and 255 drive the pin as a plain low and high (compare output
 * disconnected; fast PWM would give a 1/256 spike at 0, and simavr 1.6 gives 0 % at 255). */
static void write(int32_t value) {
#if PWM_PIN9
  if (value <= 0 || value >= 255) {
    TCCR1A = 1 << WGM10;
    if (value <= 0) PORTB &= (uint8_t)~(1 << PB1);
    else PORTB |= 1 << PB1;
    return;
  }
  TCCR1A = (1 << COM1A1) | (1 << WGM10);
  OCR1A = (uint16_t)value;
  return;
#endif
#if DRIVE_PWM
  if (value <= 0 || value >= 255) {
    TCCR0A = (1 << WGM01) | (1 << WGM00);
    if (value <= 0)
      PORTD &= (uint8_t) ~(1 << PD6);
    else
      PORTD |= 1 << PD6;
    return;
  }
  TCCR0A = (1 << COM0A1) | (1 << WGM01) | (1 << WGM00);
#endif
  OCR0A = (uint8_t)value;
}

int main(void) {
  UCSR0A = 1 << U2X0; /* 9600 baud as the Arduino core sets it: U2X0, UBRR 207 */
  UBRR0 = 207;
  UCSR0B = 1 << TXEN0;
  ADCSRA = (1 << ADEN) | 7; /* prescaler 128: 125 kHz */
  TCCR0B = 3;               /* Timer0 /64: 976.5625 Hz fast PWM */
#if PWM_PIN9
  TCCR1A = 1 << WGM10; /* 8-bit phase correct, /64: 490 Hz, as the Arduino core */
  TCCR1B = 3;
  DDRB |= 1 << PB1;
#elif DRIVE_PWM
  TCCR0A = (1 << COM0A1) | (1 << WGM01) | (1 << WGM00);
  DDRD |= 1 << PD6;
#else
  TCCR0A = (1 << WGM01) | (1 << WGM00);
#endif
#if TIMING_GRID
  OCR1A = 24999; /* 16 MHz / 64 / 25,000 = 10 Hz */
  TCCR1B = (1 << WGM12) | 3;
  TIMSK1 = 1 << OCIE1A;
#endif
  sei();
  int32_t u = 0; /* PWM counts, Q8 */
  int16_t previous = 0;
  for (uint16_t k = 0;; ++k) {
#if TIMING_GRID
    while (!tick) {
    }
    tick = 0;
#endif
    const int16_t r = (k / 60) % 2 == 0 ? 716 : 204; /* 3.5 V, 1 V in ADC counts */
    const int16_t y = (int16_t)convert(OUTPUT_CHANNEL);
    _delay_loop_2(kLatencyLoops);
    /* u(k) = u(k-1) + K e(k) - K z e(k-1), K = 1.6 V/V = 0.398 PWM/ADC counts, z = 0.9594 */
    const int16_t e = r - y;
    u += 102L * e - 98L * previous;
    previous = e;
    if (u < 0) u = 0;
    if (u > (255L << 8)) u = 255L << 8;
    write(u >> 8);
    field('r', (uint16_t)((r * 500L + 512) / 1024), '\t');
    field('y', (uint16_t)(y * 500L / 1024), '\t');
    field('u', (uint16_t)((u >> 8) * 500L / 255), '\n');
#if !TIMING_GRID
    for (uint8_t i = 0; i < 10; ++i) _delay_loop_2(40000); /* 10 x 160,000 cycles */
#endif
  }
}
