#pragma once
/// Host-native run: the control core with hal/host against the simulated plant.
#include <cstdint>

#include "firmware/core/application.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace sim {

struct RunResult {
  telemetry::Telemetry telemetry;  ///< lines as they left the UART, stamped with simulated time
  core::LoopCounters counters;
  uint32_t missedSamples = 0;
  uint32_t watchdogTimeouts = 0;
  double simulatedSeconds = 0;
  double finalOutput = 0;  ///< plant output (V) at the end
};

RunResult runHostNative(const Scenario& scenario,
                        const core::ControllerGains& gains = core::ControllerGains());

}  // namespace sim
}  // namespace lazo
