#pragma once
/// The lab's experiment predicted the way `lazo design` does it: the firmware core's law in
/// double arithmetic (core_law.hpp) on the plant integrated exactly, the reference the firmware
/// makes (square wave, potentiometer, fixed), the output limits and the anti-windup policy of
/// the record, each output applied board::kActuationDelayUs after its sample as on the UNO. No
/// converter quantisation: the firmware's runs (host-native, simavr) differ from it by that only.
#include <vector>

#include "host/sim/edge_report.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace sim {

struct Prediction {
  std::vector<telemetry::Record> samples;  ///< at each sampling instant k Ts: r, y, u (V)
  std::vector<Edge> edges;                 ///< findEdges of the samples
};

/// Runs scenario.settings() on the scenario's plant with its disturbances, as the host-native run
/// does (the core's own law in its fixed point: the firmware within an ADC count), or on `plant`
/// when given (any SISO model, from rest, input offsets only; the core's difference equation in
/// double arithmetic; sends and resets not modelled). Throws std::invalid_argument for an invalid
/// scenario.
Prediction predictExperiment(const Scenario& scenario, double edgeThreshold = 0.2,
                             const lti::StateSpace* plant = nullptr);

}  // namespace sim
}  // namespace lazo
