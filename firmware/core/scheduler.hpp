#pragma once
/// Rate-group scheduler on the sample tick (ArduPilot's static task table, without budgets).
///
/// Each task counts down the ticks to its next run in whole ticks, so due ticks stay on the grid
/// phase + n * period: no drift. A tick that arrives late (the caller skipped ticks) runs each
/// overdue task once, not once per missed period (no catch-up burst), and the skipped ticks are
/// counted.
#include <stddef.h>
#include <stdint.h>

namespace lazo {
namespace core {

struct TaskSpec {
  uint16_t periodTicks;  ///< 1..32767
  uint16_t phaseTicks;   ///< first due tick, 0..32767
};

template <size_t kTasks>
class Scheduler {
  static_assert(kTasks <= 8, "due() returns one bit per task");

 public:
  constexpr explicit Scheduler(const TaskSpec (&table)[kTasks]) : table_(table) {
    for (size_t i = 0; i < kTasks; ++i) countdown_[i] = int16_t(table[i].phaseTicks);
  }

  /// Bit i set: task i is due at this tick, in table order. Ticks must not decrease; the first
  /// call is tick 0 or later.
  uint8_t due(uint32_t tick) {
    const uint32_t gap = tick - lastTick_;
    const int16_t elapsed = gap > 0x3fff ? int16_t(0x3fff) : int16_t(gap);
    if (started_ && elapsed > 1) missedTicks_ += gap - 1;
    started_ = true;
    lastTick_ = tick;
    uint8_t mask = 0;
    for (size_t i = 0; i < kTasks; ++i) {
      int16_t left = int16_t(countdown_[i] - elapsed);
      if (left <= 0) {
        mask |= uint8_t(1u << i);
        const int16_t period = int16_t(table_[i].periodTicks);
        do {
          left = int16_t(left + period);
        } while (left <= 0);
      }
      countdown_[i] = left;
    }
    return mask;
  }

  /// Ticks that never reached due() (each one a missed sample of a period-1 task).
  uint32_t missedTicks() const { return missedTicks_; }

 private:
  const TaskSpec (&table_)[kTasks];
  int16_t countdown_[kTasks] = {};
  uint32_t lastTick_ = 0;
  uint32_t missedTicks_ = 0;
  bool started_ = false;
};

}  // namespace core
}  // namespace lazo
