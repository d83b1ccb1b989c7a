#pragma once
/// The seed's figure layout (001, Figs. 11 and 12): reference and output above, control below,
/// and the switch and potentiometer inputs in a third panel when they vary during the run.
#include <string>
#include <vector>

#include "firmware/core/reference.hpp"
#include "host/plot/plot.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace sim {

struct TelemetryTrace {
  std::vector<telemetry::Record> records;
  std::string name;  ///< legend prefix, e.g. "simavr" or "bench"
};

struct TelemetryPlotOptions {
  double edgeThreshold =
      core::kEdgeStepVolts;  ///< V: a reference change this large is an edge (findEdges)
  double band = 0.02;        ///< settling band, shaded: |y - r| <= band |r| (the edge reports')
  /// When given, its potentiometer (A1, V) and switch (pin 7, drawn as 0 or 5 V) profiles are
  /// drawn in a third panel if they change within the run; otherwise that panel is left out. Its
  /// disturbances are marked in every panel (a labelled dash-dot line at each).
  const Scenario* scenario = nullptr;
};

/// The figure plotTelemetry() renders.
plot::Figure telemetryFigure(const std::vector<TelemetryTrace>& traces, const std::string& title,
                             const TelemetryPlotOptions& options = TelemetryPlotOptions());

/// Writes a PNG of one or more traces; the first trace's reference, its 2 % band (shaded) and
/// its edges (vertical markers) are drawn. Throws on failure.
void plotTelemetry(const std::vector<TelemetryTrace>& traces, const std::string& path,
                   const std::string& title,
                   const TelemetryPlotOptions& options = TelemetryPlotOptions());

}  // namespace sim
}  // namespace lazo
