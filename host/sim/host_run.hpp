#pragma once
/// Host-native run: the control core with hal/host against the simulated plant, on the same
/// scenario as a simavr run (image record, saved settings, bytes sent, resets).
#include <cstdint>
#include <vector>

#include "firmware/core/application.hpp"
#include "firmware/core/board.hpp"
#include "host/lti/state_space.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace sim {

struct RunResult {
  telemetry::Telemetry telemetry;  ///< lines as they left the UART, stamped with simulated time
  core::LoopCounters counters;     ///< of the application running at the end
  /// Over the whole run: what each application counted, also those a reset ended.
  uint64_t linesDropped = 0;
  uint32_t missedSamples = 0;
  uint32_t watchdogTimeouts = 0;
  double simulatedSeconds = 0;
  double finalOutput = 0;          ///< plant output (V) at the end
  core::Settings finalSettings{};  ///< what the board ran at the end
  /// At each sampling instant k Ts: the core's reference, the plant's output (exact, at the
  /// instant), the PWM it then applied (V of the 5 V scale); the samples a reset interrupted too.
  std::vector<telemetry::Record> samples;
  std::array<uint8_t, board::kEepromBytes> eeprom{};  ///< its EEPROM at the end
};

/// Throws std::invalid_argument for an invalid scenario. `plant`, when given, replaces the
/// scenario's ladder (any SISO model, from rest, the scenario's input offsets only): lazo design's
/// prediction for a plant that is no ladder, with the same core, converters and UART.
RunResult runHostNative(const Scenario& scenario, const lti::StateSpace* plant = nullptr);

}  // namespace sim
}  // namespace lazo
