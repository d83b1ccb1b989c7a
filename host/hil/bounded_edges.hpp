#pragma once
/// A run's edges against the time-optimal bound (host/control/time_optimal): "x times the limit".
/// Measured on the plant's true output at the sampling instants, which the harness knows exactly,
/// not on the two-decimal print (10 mV, two ADC counts), so that ratios and steady errors are
/// not rounded by the telemetry format.
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "host/control/experiment.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/sim/edge_report.hpp"

namespace lazo {
namespace hil {

/// One record per sample k: t = k Ts, r and u from the telemetry line of sample k, y the plant's
/// output at that sample's A2 conversion start. Throws std::runtime_error when the run has fewer
/// samples than lines.
std::vector<telemetry::Record> samplesOf(const HilResult& run);
/// Line k is sample k: no reset, power cycle or hang injected, and a line for every sample (the
/// last one's may still be in the UART).
bool linesMatchSamples(const HilResult& run);

struct BoundedEdge {
  sim::Edge edge;                ///< findEdges of the samples (2 % band of the new reference)
  double bound = 0;              ///< s, from rest at edge.from (the first edge: the initial output)
  std::optional<double> ratio;   ///< settling / bound; empty: never settles within the edge
  double steadyErrorCounts = 0;  ///< r - mean y over the edge's last second, ADC counts (5/1024 V)
};

/// The edges of the samples with their bounds (computed once per (from, to) by `bounds`).
std::vector<BoundedEdge> boundedEdges(const std::vector<telemetry::Record>& samples,
                                      control::BoundTable& bounds);

/// "3.8 s" or "never"; "1.17x" or "-" (never settles): the cells of the edge tables.
std::string settlingText(const BoundedEdge& e);
std::string ratioText(const BoundedEdge& e);
nlohmann::json boundedEdgeJson(const BoundedEdge& e);
/// How the edge tables measure (the engine's definition on the plant's samples, and the bound),
/// clauses separated by "; ".
std::string boundedEdgeBasis();

/// The last edge of each direction (the steady square wave), if any.
struct SteadyEdges {
  std::optional<BoundedEdge> high, low;
};
SteadyEdges steadyEdges(const std::vector<BoundedEdge>& edges);

}  // namespace hil
}  // namespace lazo
