#include "host/sim/run_outputs.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "firmware/core/board.hpp"
#include "host/cli/options.hpp"
#include "host/plot/plot.hpp"
#include "host/record/record_json.hpp"
#include "host/sim/host_run.hpp"
#include "host/sim/telemetry_plot.hpp"
#include "host/telemetry/csv.hpp"

namespace lazo {
namespace sim {

namespace {

// 100-ms slots between the first and the last line that no line arrived in (counted from the
// lines, as lazo hil counts them: a reset loses the line it cuts, which no counter of the
// firmware sees).
uint64_t slotsWithoutALine(const std::vector<telemetry::Record>& r) {
  uint64_t missing = 0;
  for (size_t i = 1; i < r.size(); ++i) {
    const double slots = std::round((r[i].t - r[i - 1].t) / board::kSamplePeriodS);
    if (slots > 1) missing += uint64_t(slots) - 1;
  }
  return missing;
}

}  // namespace

RunSummary hostNativeSummary(const Scenario& scenario, const RunResult& result,
                             double wallSeconds) {
  RunSummary summary;
  summary.kind = "host-native";
  summary.scenario = scenario;
  summary.telemetry = &result.telemetry;
  summary.samples = &result.samples;
  summary.simulatedSeconds = result.simulatedSeconds;
  summary.wallSeconds = wallSeconds;
  summary.linesDropped = result.linesDropped;
  summary.missedSamples =
      std::max<uint64_t>(result.missedSamples, slotsWithoutALine(result.telemetry.records));
  return summary;
}

void RunOutputs::add(CLI::App& c) {
  c.add_option("--csv", csv, "CSV output t,r,y,u (s, V)")
      ->check(cli::outputFile())
      ->capture_default_str();
  c.add_option("--lines", lines,
               "Telemetry lines, rewritten from the parsed records (malformed ones marked)")
      ->check(cli::outputFile())
      ->capture_default_str();
  c.add_option("--plot", plot, "PNG plot (reference, output, control)")
      ->check(cli::outputFile())
      ->capture_default_str();
  c.add_flag("--no-plot", noPlot, "Do not write the PNG");
  c.add_flag("--json", json, "Print the metrics as JSON instead of text");
  c.add_option("--edge-threshold", edgeThreshold, "Reference change that starts an edge, V")
      ->transform(cli::number(0.01, 5, "V"))
      ->capture_default_str();
}

void RunOutputs::validate() const {
  cli::requireOutputFile("--csv", csv);
  cli::requireOutputFile("--lines", lines);
  if (!noPlot) cli::requireOutputFile("--plot", plot);
  if (!noPlot) plot::requireImagePath("--plot", plot);
  cli::requireDistinctOutputs({{"--csv", csv}, {"--lines", lines}, {"--plot", noPlot ? "" : plot}});
}

namespace {

// The board's own account of what it runs: its boot and state lines.
nlohmann::json boardLines(const telemetry::Telemetry& t) {
  nlohmann::json lines = nlohmann::json::array();
  for (const auto& r : t.replies) lines.push_back(r.text);
  return lines;
}

// The seed's figures belong to the seed's run only: its controller on its plant throughout, no
// command sent (--send) or taken through the pty (an acknowledgement that changed the loop).
bool showsSeedFigures(const RunSummary& run) {
  return isSeedRun(run.scenario) && run.telemetry->loopChanges().empty();
}

nlohmann::json summaryJson(const RunSummary& run, const std::vector<Edge>& edges, Basis basis,
                           double edgeThreshold) {
  // null, with the reason beside, where plain telemetry gave nothing to count from.
  const nlohmann::json dropped =
      run.droppedNotMeasured.empty() ? nlohmann::json(run.linesDropped) : nlohmann::json();
  nlohmann::json j = {
      {"kind", run.kind},
      {"simulated_time", run.simulatedSeconds},
      {"wall_time", run.wallSeconds},
      {"fast_forwarded", run.fastForwarded},
      {"lines", run.telemetry->records.size()},
      {"lines_malformed", run.telemetry->rejected.size()},
      {"lines_dropped", dropped},
      {"missed_samples", run.missedSamples},
      {"controller", run.controller.empty() ? record::describe(run.scenario.settings().controller)
                                            : run.controller},
      {"settings",
       run.controller.empty() ? record::toJson(run.scenario.settings()) : nlohmann::json(nullptr)},
      {"board_lines", boardLines(*run.telemetry)},
      {"plant",
       {{"r1", run.scenario.plant.r1},
        {"r2", run.scenario.plant.r2},
        {"c1", run.scenario.plant.c1},
        {"c2", run.scenario.plant.c2}}}};
  if (!run.scenario.plantSource.empty()) j["plant"]["source"] = run.scenario.plantSource;
  j["disturbances"] = toJson(run.scenario.disturbances);
  if (!run.droppedNotMeasured.empty()) j["lines_dropped_not_measured"] = run.droppedNotMeasured;
  j["loop_changes"] = nlohmann::json::array();
  for (const auto& c : run.telemetry->loopChanges()) {
    j["loop_changes"].push_back({{"t", c.t}, {"reply", c.text}});
  }
  j["edge_basis"] = analysis::definitionText(basis);
  j["edges"] = nlohmann::json::array();
  const bool seed = showsSeedFigures(run);
  for (const auto& e : edges) j["edges"].push_back(edgeToJson(e, seed));
  if (basis == Basis::kPlantSamples) {
    // The same engine on the lines, for a comparison with a bench log or the dashboard's page.
    j["telemetry_edges"] = nlohmann::json::array();
    for (const auto& e : findEdges(run.telemetry->records, edgeThreshold)) {
      j["telemetry_edges"].push_back(edgeToJson(e, seed));
    }
  }
  j.update(run.extra);
  return j;
}

}  // namespace

bool isSeedRun(const Scenario& s) {
  // Commands sent during the run may change the law (`ctl`, `k`): then it is not the seed's run.
  return s.sends.empty() && record::isSeedController(s.settings().controller) &&
         s.plant == plant::RcLadder();
}

namespace {

/// The telemetry lines as the firmware printed them; the malformed and the partial last line as
/// comments.
std::string telemetryText(const RunSummary& run) {
  const auto& records = run.telemetry->records;
  std::ostringstream text;
  for (const auto& rec : records) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "r:%.2f\ty:%.2f\tu:%.2f\n", rec.r, rec.y, rec.u);
    text << buf;
  }
  for (const auto& bad : run.telemetry->rejected) text << "# malformed: " << bad.text << "\n";
  if (!run.partial.empty()) text << "# partial: " << run.partial << "\n";
  return text.str();
}

/// The text report's head: the run's speed, the controller and its changes, the plant, the
/// disturbances and the telemetry's counts.
void printRunHead(const RunSummary& run,
                  const std::vector<telemetry::LineAssembler::Line>& changes) {
  const auto& records = run.telemetry->records;
  std::printf("%s run: %.1f s simulated in %.3f s wall (%.0fx real time", run.kind.c_str(),
              run.simulatedSeconds, run.wallSeconds,
              run.wallSeconds > 0 ? run.simulatedSeconds / run.wallSeconds : 0.0);
  if (run.fastForwarded >= 0.005) {
    std::printf("; %.0f %% of the cycles fast-forwarded, idle busy-waits", 100 * run.fastForwarded);
  }
  std::printf(")\n");
  if (!run.controller.empty()) {
    std::printf("controller: %s\n", run.controller.c_str());
  } else {
    std::printf("controller: %s%s\n", record::describe(run.scenario.settings().controller).c_str(),
                run.scenario.saved ? " (saved in the board's EEPROM at start)" : " (the image's)");
  }
  if (!changes.empty()) {
    std::printf("changed during the run by %zu command(s), the board's acknowledgements:\n",
                changes.size());
    for (size_t i = 0; i < changes.size() && i < 8; ++i) {
      std::printf("  t = %.2f s  %s\n", changes[i].t, changes[i].text.c_str());
    }
    if (changes.size() > 8) std::printf("  ... and %zu more\n", changes.size() - 8);
  }
  if (!run.scenario.plantSource.empty()) {
    std::printf("plant: %s\n", run.scenario.plantSource.c_str());
  }
  if (!run.scenario.disturbances.empty()) {
    std::printf("disturbances: %s\n", describe(run.scenario.disturbances).c_str());
  }
  const std::string dropped = run.droppedNotMeasured.empty()
                                  ? std::to_string(run.linesDropped) + " dropped"
                                  : "dropped lines not measured (" + run.droppedNotMeasured + ")";
  std::printf("telemetry: %zu lines, %zu malformed, %s, %llu samples missed\n", records.size(),
              run.telemetry->rejected.size(), dropped.c_str(),
              static_cast<unsigned long long>(run.missedSamples));
}

}  // namespace

void RunOutputs::write(const RunSummary& run, const RunSummary* other) const {
  const auto& records = run.telemetry->records;
  // Commands through the pty (`lazo tune`, a terminal) may have changed the law: then the report
  // names the changes, and the seed's figures are not this run's to compare with.
  const auto changes = run.telemetry->loopChanges();
  telemetry::writeFileAtomically(lines, telemetryText(run));
  telemetry::writeCsv(csv, telemetry::recordsToTable(records));
  if (!noPlot) {
    std::vector<TelemetryTrace> traces{{records, run.kind}};
    if (other) traces.push_back({other->telemetry->records, other->kind});
    TelemetryPlotOptions options;
    options.edgeThreshold = edgeThreshold;
    options.scenario = &run.scenario;  // switch and potentiometer, drawn when they vary
    plotTelemetry(traces, plot,
                  title.empty() ? "lazo " + run.kind + ": " +
                                      record::describe(run.scenario.settings().controller) +
                                      (changes.empty() ? "" : " at start, then changed")
                                : title,
                  options);
  }
  // Both runs on one basis: the plant's samples when both have them, else the lines.
  const bool onSamples = run.samples && (!other || other->samples);
  const Basis basis = onSamples ? Basis::kPlantSamples : Basis::kTelemetry;
  const auto edges = findEdges(onSamples ? *run.samples : records, edgeThreshold);
  std::vector<Edge> otherEdges;
  if (other) {
    otherEdges = findEdges(onSamples ? *other->samples : other->telemetry->records, edgeThreshold);
  }
  if (json) {
    nlohmann::json j = summaryJson(run, edges, basis, edgeThreshold);
    if (other) j["compared_with"] = summaryJson(*other, otherEdges, basis, edgeThreshold);
    if (!run.partial.empty()) j["partial"] = run.partial;
    j["files"] = {{"csv", csv}, {"telemetry_text", lines}, {"plot", noPlot ? "" : plot}};
    // A reply line that noise corrupted (board_lines) may hold bytes that are no UTF-8: each
    // is written as U+FFFD rather than failing the whole report.
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return;
  }
  printRunHead(run, changes);
  if (!run.extraText.empty()) std::printf("%s", run.extraText.c_str());
  if (!run.partial.empty()) std::printf("partial: %s\n", run.partial.c_str());
  if (!run.edgesInExtraText) {
    std::printf("%s",
                formatEdgeTable(edges, basis, other ? &otherEdges : nullptr, "lazo " + run.kind,
                                other ? "lazo " + other->kind : "", showsSeedFigures(run))
                    .c_str());
  }
  std::printf("wrote %s, %s%s%s\n", csv.c_str(), lines.c_str(), noPlot ? "" : ", ",
              noPlot ? "" : plot.c_str());
}

}  // namespace sim
}  // namespace lazo
