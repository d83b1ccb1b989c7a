#pragma once
// simavr 1.6 lacks the ATmega328P's phase-correct PWM modes (Debian's build: no entry for them in
// its mode table). A timer put in one, as the Arduino core's init() does with Timers 1 and 2
// (mode 1, prescaler 64, for analogWrite on pins 9, 10, 11 and 3), runs with TOP = 0: an
// overflow at every timer clock, a cycle timer every 64 CPU cycles, two thirds of all the events
// of an Arduino sketch's run and a bound on every fast-forward. The datasheet's timer overflows
// at BOTTOM once per 2 * TOP clocks (ATmega328P datasheet, 15.9.4 and 18.7.4).
//
// The repair gives such a timer the datasheet's overflow period and TOP, so its TOVn flag (and
// interrupt) comes at the right rate; the count it reads back rises over the whole period instead
// of rising and falling (simavr has no dual-slope count). The compare outputs stay as simavr 1.6
// has them (none): the harness takes the duty of a pin on these timers from the registers.

extern "C" {
#include <avr_timer.h>
#include <sim_avr.h>
}

namespace lazo {
namespace hil {

class PhaseCorrectTimers {
 public:
  /// The MCU's timers (after avr_init).
  void attach(avr_t* avr);
  /// Repairs each timer left in a phase-correct mode with simavr's TOP of 0 (after the image
  /// configured it, or a write of OCRnx made simavr reconfigure it); returns how many. Three
  /// comparisons when there is nothing to do: called after every avr_run().
  int repair(avr_t* avr);

 private:
  avr_timer_t* timers_[4] = {};
  int count_ = 0;
};

}  // namespace hil
}  // namespace lazo
