#pragma once
/// Rate-group scheduler on the sample tick (ArduPilot's static task table, without budgets).
///
/// Each task runs when the tick reaches its next due tick; due ticks lie on the grid
/// phase + n * period, so there is no drift. A tick that arrives late (the caller skipped
/// ticks) runs each overdue task once, not once per missed period, and counts the missed periods.
#include <stddef.h>
#include <stdint.h>

namespace lazo {
namespace core {

struct TaskSpec {
  uint16_t periodTicks;  ///< >= 1
  uint16_t phaseTicks;   ///< first due tick
};

template <size_t kTasks>
class Scheduler {
  static_assert(kTasks <= 8, "due() returns one bit per task");

 public:
  explicit Scheduler(const TaskSpec (&table)[kTasks]) : table_(table) {
    for (size_t i = 0; i < kTasks; ++i) nextDue_[i] = table[i].phaseTicks;
  }

  /// Bit i set: task i is due at this tick, in table order. Ticks must not decrease.
  uint8_t due(uint32_t tick) {
    uint8_t mask = 0;
    for (size_t i = 0; i < kTasks; ++i) {
      if (tick < nextDue_[i]) continue;
      mask |= uint8_t(1u << i);
      const uint16_t period = table_[i].periodTicks;
      nextDue_[i] += period;
      if (nextDue_[i] <= tick) {  // late: skip to the next grid point after tick
        const uint32_t behind = (tick - nextDue_[i]) / period + 1;
        missedPeriods_ += behind;
        nextDue_[i] += behind * period;
      }
    }
    return mask;
  }

  uint32_t missedPeriods() const { return missedPeriods_; }

 private:
  const TaskSpec (&table_)[kTasks];
  uint32_t nextDue_[kTasks];
  uint32_t missedPeriods_ = 0;
};

}  // namespace core
}  // namespace lazo
