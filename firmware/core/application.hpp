#pragma once
/// The seed's controller (001, Listing 1) as tasks on the sample tick:
///   every 500 ms  poll the mode switch (pin 7: HIGH potentiometer, LOW square wave)
///   every 6 s     toggle the square wave (3.5 V first, then 1 V), in square-wave mode only
///   every 100 ms  PI step: r, y (A2) -> u (pin 6)
///   every 100 ms  telemetry line r/y/u
/// Tasks that change the reference run before the PI step of the same tick, so a half period of
/// the square wave is exactly 60 samples.
#include <stdint.h>

#include "controller_config.hpp"
#include "difference_equation.hpp"
#include "hal/hal.hpp"
#include "reference.hpp"
#include "scheduler.hpp"

namespace lazo {
namespace core {

struct ControllerGains {
  int16_t e0Q15 = controller_constants::kGainE0Q15;
  int16_t e1Q15 = controller_constants::kGainE1Q15;
};

/// What the last PI step used and produced, for telemetry and tests.
struct LoopSnapshot {
  int16_t referenceQ1 = 0;
  uint16_t outputCounts = 0;
  uint8_t pwmCounts = 0;
};

struct LoopCounters {
  uint32_t samples = 0;       ///< PI steps run
  uint32_t linesQueued = 0;   ///< telemetry lines handed to the UART
  uint32_t linesDropped = 0;  ///< telemetry lines dropped whole because the UART buffer was full
};

template <AntiWindup kMode>
class Application {
 public:
  /// constexpr, so that the firmware's instance is built at compile time (no start-up code).
  constexpr explicit Application(ControllerGains gains = ControllerGains())
      : pi_({gains.e0Q15, gains.e1Q15, 0}, 0, kPwmMaxCounts), scheduler_(kTaskTable) {}

  /// Runs the tasks due at this sample. Called once per sample from the main loop.
  void onSample(const hal::Sample& sample);

  const LoopSnapshot& snapshot() const { return snapshot_; }
  const LoopCounters& counters() const { return counters_; }
  /// Samples that never reached the loop (it was still busy when the next one was converted).
  uint32_t missedSamples() const { return scheduler_.missedTicks(); }
  ReferenceMode mode() const { return mode_; }

 private:
  enum Task : uint8_t { kPollSwitch, kToggleSquare, kControl, kTelemetry, kTaskCount };
  static constexpr TaskSpec kTaskTable[kTaskCount] = {
      {500 / kSamplePeriodMs, 0},                        // kPollSwitch
      {6000 / kSamplePeriodMs, 6000 / kSamplePeriodMs},  // kToggleSquare
      {1, 0},                                            // kControl
      {1, 0},                                            // kTelemetry
  };

  // The control step, ADC result to PWM write, and the PI's preparation of the next one, which is
  // off that path. Kept out of line so that the HIL profiler can time them by their symbols (each
  // costs one call).
  __attribute__((noinline)) uint8_t control(int16_t referenceQ1, uint16_t outputCounts);
  __attribute__((noinline)) void prepareNextControl();
  int16_t reference(uint16_t potentiometerCounts) const;
  void sendTelemetry();

  DifferenceEquation<CountsArithmetic, 2, kMode> pi_;
  Scheduler<kTaskCount> scheduler_;
  SquareWave square_;
  ReferenceMode mode_ = ReferenceMode::kSquareWave;
  LoopSnapshot snapshot_;
  LoopCounters counters_;
};

template <AntiWindup kMode>
constexpr TaskSpec Application<kMode>::kTaskTable[];

}  // namespace core
}  // namespace lazo
