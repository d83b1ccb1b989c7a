#pragma once
// Fast-forward through a busy-wait, exactly. A sketch that never sleeps (loop() polling millis(),
// analogRead() waiting on ADSC, Serial.write() waiting for room) spends most of its cycles in a
// loop whose every pass leaves the machine as it found it: the same PC, registers, SREG, RAM and
// I/O space. Such a pass changes nothing, so it repeats unchanged until something outside the CPU
// acts: a simavr cycle timer (a timer's overflow or compare, the ADC's or the UART's completion,
// the watchdog) or one of the harness's own events (a received byte, a reset, the run's end).
// Skipping whole passes up to just before the next of those leaves every later cycle as it would
// have been, so the run is the same to the cycle (tests/hil/spin_fast_forward_test.cpp compares
// runs with and without it).
//
// A pass that reads a timer's count is never idle, since the count changes with time: the harness
// counts those reads (and every write it sees) as activity, and a pass with activity is not a
// fixed point. Arduino's delay() polls micros(), which reads TCNT0: it runs cycle by cycle.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" {
#include <sim_avr.h>
}

namespace lazo {
namespace hil {

class SpinFastForward {
 public:
  /// After each avr_run() (a batch of instructions up to the next cycle timer or a change of
  /// the I flag): true when the CPU is back at a state it had a pass ago, with no interrupt
  /// pending. `activity` counts what the harness saw the image do (timer counts read, register
  /// writes, conversions, bytes): a pass during which it changed is not a fixed point.
  bool steady(avr_t* avr, uint64_t activity);
  /// After steady(): skips whole passes, never to or past `limit` (the harness's next event,
  /// absolute cycles) or the next cycle timer. Returns the cycles skipped.
  uint64_t skip(avr_t* avr, uint64_t limit);

  uint64_t skippedCycles() const { return skipped_; }

 private:
  // The machine at one visit of the head: data space (registers, I/O, RAM), then SREG's bits.
  struct Visit {
    std::vector<uint8_t> state;
    uint64_t cycle = 0;   // seen last
    uint64_t period = 0;  // cycles of the pass that came back to it
    uint64_t activity = 0;
  };
  // A pass may go through the head several times (a scheduler's loop over its tasks): each
  // visit is compared with the last few.
  static constexpr std::size_t kVisits = 4;
  static constexpr uint32_t kMinBackoff = 64;
  static constexpr uint32_t kMaxBackoff = 4096;
  static constexpr uint32_t kMaxPassInstructions = 2000;
  static constexpr uint32_t kMaxMisses = 16;

  void watch(const avr_t* avr);
  void record(const avr_t* avr, uint64_t activity);
  void giveUp();
  const Visit* matching(const avr_t* avr, uint64_t activity) const;

  bool watching_ = false;
  uint32_t head_ = 0;  // the PC whose visits are compared
  std::array<Visit, kVisits> visits_;
  std::size_t recorded_ = 0;   // visits recorded since the head was picked
  uint32_t instructions_ = 0;  // since the last visit
  uint32_t misses_ = 0;        // visits in a row that matched none
  uint32_t untilWatch_ = 0;    // instructions before the next head is picked
  uint32_t backoff_ = kMinBackoff;
  Visit* steady_ = nullptr;  // the visit steady() came back to
  uint64_t skipped_ = 0;
};

}  // namespace hil
}  // namespace lazo
