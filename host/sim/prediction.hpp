#pragma once
/// The lab's experiment predicted the way `lazo design` does it: the host-native run
/// (host_run.hpp), the firmware core in its own fixed point with the UNO's converters and UART,
/// on the scenario's ladder or any SISO model; the edges by the one engine on its samples.
#include <vector>

#include "firmware/core/reference.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace sim {

struct Prediction {
  std::vector<telemetry::Record> samples;  ///< at each sampling instant k Ts: r, y, u (V)
  std::vector<Edge> edges;                 ///< findEdges of the samples
};

/// Runs scenario.settings() on the scenario's plant with its disturbances (runHostNative), or on
/// `plant` when given (any SISO model, from rest, input offsets only). Throws
/// std::invalid_argument for an invalid scenario.
Prediction predictExperiment(const Scenario& scenario, double edgeThreshold = core::kEdgeStepVolts,
                             const lti::StateSpace* plant = nullptr);

}  // namespace sim
}  // namespace lazo
