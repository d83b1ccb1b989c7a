#pragma once
/// What `lazo sim` and `lazo hil` write and print after a run: telemetry lines, CSV t,r,y,u, a PNG
/// in the seed's layout, and per-edge metrics as text or JSON.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "firmware/core/reference.hpp"
#include "host/cli/cli_fwd.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace sim {

struct RunSummary {
  std::string kind;  ///< "host-native" or "simavr"
  Scenario scenario;
  const telemetry::Telemetry* telemetry = nullptr;
  /// The plant's output at each sampling instant (host-native; simavr when its lines map one to
  /// one onto its samples): the edges are measured on these; null: on the telemetry lines.
  const std::vector<telemetry::Record>* samples = nullptr;
  double simulatedSeconds = 0, wallSeconds = 0;
  /// simavr: the share of the cycles skipped as idle busy-wait passes (host/hil/
  /// spin_fast_forward.hpp); 0: none, or host-native.
  double fastForwarded = 0;
  uint64_t linesDropped = 0, missedSamples = 0;
  /// Why linesDropped was not measured (plain telemetry carries no sample numbers); empty: it was.
  std::string droppedNotMeasured;
  nlohmann::json extra = nlohmann::json::object();  ///< kind-specific figures for --json
  std::string extraText;                            ///< and for the text report
  /// The text report's edges are in extraText (`lazo hil --versus`): no second table of them.
  bool edgesInExtraText = false;
  std::string partial;  ///< why the run ended early (a signal); empty: it ran to its end
  /// What the image runs, when its record does not say (a foreign image); empty: the
  /// scenario's controller.
  std::string controller;
};

struct RunResult;

/// The summary of a host-native run (it points into result, which must outlive it).
RunSummary hostNativeSummary(const Scenario& scenario, const RunResult& result,
                             double wallSeconds = 0);

/// The seed's controller on the seed's plant, no commands sent: only then do reports show the
/// seed's figures.
bool isSeedRun(const Scenario& s);

struct RunOutputs {
  explicit RunOutputs(std::string stem)
      : csv(stem + ".csv"), lines(stem + ".txt"), plot(stem + ".png") {}
  std::string csv, lines, plot, title;
  bool json = false;
  bool noPlot = false;
  double edgeThreshold = core::kEdgeStepVolts;
  void add(CLI::App& command);
  /// Refuses outputs that cannot be written (before the run); throws std::invalid_argument.
  void validate() const;
  /// Writes the files and prints the report; `other` (may be null) is printed beside.
  void write(const RunSummary& run, const RunSummary* other) const;
};

}  // namespace sim
}  // namespace lazo
