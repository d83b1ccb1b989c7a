// Runs on the ATmega328P (in simavr): the state feedback's assembly product (mulHigh) against
// exact 64-bit integer arithmetic and against its portable form, over edge cases and pseudo-random
// operands of the whole int16 x int32 range. Prints one line on the UART, which the test checks:
// "mulHigh: N cases, M differ" (and the first difference).
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "firmware/core/state_feedback.hpp"

namespace {

void put(char c) {
  while (!(UCSR0A & _BV(UDRE0))) {
  }
  UDR0 = c;
}

void putText(const char* s) {
  while (*s) put(*s++);
}

void putHex(uint32_t v) {
  for (int8_t shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(v >> shift) & 0xF]);
}

void putDecimal(uint16_t v) {
  char digits[6];
  uint8_t n = 0;
  do {
    digits[n++] = char('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) put(digits[--n]);
}

uint32_t state = 2463534242u;
uint32_t next() {  // xorshift32
  state ^= state << 13;
  state ^= state >> 17;
  state ^= state << 5;
  return state;
}

}  // namespace

int main() {
  UCSR0B = _BV(TXEN0);
  const int16_t edgeC[] = {0, 1, -1, 2, -2, 127, 128, -128, 255, 256, 32767, -32768};
  const int32_t edgeV[] = {0,
                           1,
                           -1,
                           255,
                           256,
                           65535,
                           65536,
                           -65536,
                           -65537,
                           16777215,
                           -16777216,
                           2147483647L,
                           (-2147483647L - 1),
                           1073741823L,
                           -1073741824L};
  uint16_t cases = 0, differ = 0;
  int16_t firstC = 0;
  int32_t firstV = 0;
  auto check = [&](int16_t c, int32_t v) {
    volatile int16_t vc = c;  // keep the compiler from folding the products
    volatile int32_t vv = v;
    const int32_t exact = int32_t((int64_t(vc) * int64_t(vv)) >> 16);
    const int32_t got = lazo::core::mulHigh(vc, vv);
    const int32_t portable = lazo::core::mulHighPortable(vc, vv);
    ++cases;
    if (got != exact || portable != exact) {
      if (differ++ == 0) {
        firstC = c;
        firstV = v;
      }
    }
  };
  for (int16_t c : edgeC) {
    for (int32_t v : edgeV) check(c, v);
  }
  for (uint16_t i = 0; i < 5000; ++i) {
    const uint32_t a = next();
    check(int16_t(a), int32_t(next()));
  }
  putText("mulHigh: ");
  putDecimal(cases);
  putText(" cases, ");
  putDecimal(differ);
  putText(" differ");
  if (differ) {
    putText("; first c=0x");
    putHex(uint16_t(firstC));
    putText(" v=0x");
    putHex(uint32_t(firstV));
  }
  put('\n');
  while (!(UCSR0A & _BV(TXC0))) {
  }
  cli();
  sleep_mode();  // simavr ends the run: sleeping with interrupts off
}
