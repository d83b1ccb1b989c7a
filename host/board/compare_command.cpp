// `lazo compare`: a logged bench run against the simulation of its reference, as the seed set
// Fig. 12 (bench) beside Fig. 11 (Simulink).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "firmware/core/board.hpp"
#include "host/board/command_options.hpp"
#include "host/board/compare.hpp"
#include "host/board/recorded_controller.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/plot/plot.hpp"
#include "host/record/firmware_image.hpp"
#include "host/record/record_json.hpp"
#include "host/sim/telemetry_plot.hpp"
#include "host/telemetry/csv.hpp"

namespace {

std::string defaultPlotFor(const std::string& log) {
  std::filesystem::path p(log);
  if (p.extension() == ".csv") p.replace_extension("");
  return p.string() + ".compare.png";
}

}  // namespace

namespace lazo {
namespace cli {

namespace {

struct CompareOptions {
  std::string log, plot, title, firmware, timebase = "auto";
  sim::ControllerOptions controller;
  sim::LadderOptions ladder;
  board::CompareConfig config;
  bool noPlot = false, json = false;
  CLI::Option* v1 = nullptr;
  CLI::Option* v2 = nullptr;
};

void addCompareOptions(CLI::App& c, CompareOptions& o) {
  c.add_option("log", o.log, "The logged run, CSV t,r,y,u")->required()->check(cli::inputFile());
  o.ladder.add(c, o.config.base.plant);
  o.v1 = c.add_option("--v1", o.config.base.v1Initial,
                      "Initial voltage on C1, V (default: the first logged y)")
             ->transform(cli::number(-10, 10, "V"));
  o.v2 = c.add_option("--v2", o.config.base.v2Initial,
                      "Initial voltage on C2, V (default: the first logged y)")
             ->transform(cli::number(-10, 10, "V"));
  o.controller.add(c);
  c.add_option("--timebase", o.timebase,
               "Time of each logged line: host (its t), samples (its sample k on the board's "
               "0.1 s grid, or 0.1 s per line in a log without k), auto (host "
               "unless the lines are not 0.1 s apart)")
      ->check(CLI::IsMember({"auto", "host", "samples"}))
      ->capture_default_str();
  c.add_flag("--hil", o.config.hil, "Simulate with the real .hex in simavr, not host-native");
  c.add_option("--firmware", o.firmware,
               "The image whose controller record is compared (default: this build's lazo.hex); "
               "with --hil, the image run in simavr")
      ->check(cli::inputFile(1 << 20));
  c.add_option("--plot", o.plot, "Overlay PNG (default: LOG's name with .compare.png)")
      ->check(cli::outputFile());
  c.add_flag("--no-plot", o.noPlot, "Do not write the PNG");
  c.add_option("--title", o.title, "Plot title")->check(cli::plotTitle());
  c.add_flag("--json", o.json, "Print the comparison as JSON");
  c.add_option("--edge-threshold", o.config.edgeThreshold,
               "Reference change that starts an edge, V")
      ->transform(cli::number(0.01, 5, "V"))
      ->capture_default_str();
}

/// What compareRecords takes: the log's lines and the settings the options and the log give.
struct CompareInput {
  board::CompareConfig config;
  std::vector<telemetry::Record> log;
};

CompareInput compareInput(const CompareOptions& o) {
  CompareInput in{o.config, {}};
  board::CompareConfig& config = in.config;
  config.base.plantSource = o.ladder.resolve(config.base.plant);
  config.firmware = o.firmware.empty() ? hil::defaultFirmwarePath() : o.firmware;
  config.base.image =
      record::requireDescriptor(record::readFirmwareImage(config.firmware)).defaults;
  config.base.saved = o.controller.resolve(config.base.image);
  config.controllerGiven = config.base.saved.has_value();
  const telemetry::Table table = telemetry::readCsv(o.log);
  if (!config.controllerGiven) {
    // A board's recording names the controller it ran.
    config.base.saved =
        board::recordedSettings(table.comments, o.log, config.base.image, config.controllerNote);
    config.controllerGiven = config.base.saved.has_value();
  }
  config.timebase = board::timebaseFromName(o.timebase);
  config.initialGiven = o.v1->count() > 0 || o.v2->count() > 0;
  if (config.initialGiven && o.v1->count() == 0) config.base.v1Initial = config.base.v2Initial;
  if (config.initialGiven && o.v2->count() == 0) config.base.v2Initial = config.base.v1Initial;
  config.base.plant.validate();
  in.log = telemetry::recordsFromTable(table, o.log);
  if (!in.log.empty()) {
    // The simulation replays the whole log: at most a day of it.
    cli::requireWork((in.log.back().t - in.log.front().t) / board::kSamplePeriodS,
                     sim::kMaxDurationS / board::kSamplePeriodS,
                     o.log + ": its time span in 0.1-s samples", "at most 86400 s");
  }
  return in;
}

void plotComparison(const board::Comparison& result, const CompareOptions& o,
                    const std::string& plot) {
  sim::plotTelemetry(
      {{result.measured, "measured"}, {result.simulated, "simulated (" + result.simulation + ")"}},
      plot,
      o.title.empty() ? "lazo compare: " + std::filesystem::path(o.log).filename().string() +
                            " against the " + result.simulation + " run, " +
                            record::describe(result.scenario.settings().controller)
                      : o.title);
}

void printComparison(const board::Comparison& result, const CompareOptions& o,
                     const std::string& plot) {
  if (o.json) {
    nlohmann::json j = board::comparisonToJson(result);
    j["log"] = o.log;
    j["plot"] = plot;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("%s", board::formatComparison(result, o.log).c_str());
  if (!plot.empty()) std::printf("wrote %s\n", plot.c_str());
}

}  // namespace

void addCompareCommand(CLI::App& app) {
  auto opts = std::make_shared<CompareOptions>();
  CLI::App* c = app.add_subcommand(
      "compare",
      "Replay a logged run's reference (CSV t,r,y,u from `lazo monitor`) through the "
      "simulation and compare per edge: final value, settling time, overshoot");
  addCompareOptions(*c, *opts);
  c->callback([opts] {
    const std::string plot = opts->noPlot         ? ""
                             : opts->plot.empty() ? defaultPlotFor(opts->log)
                                                  : opts->plot;
    if (!plot.empty()) cli::requireOutputFile("--plot", plot);
    plot::requireImagePath("--plot", plot);
    const CompareInput in = compareInput(*opts);
    const board::Comparison result = board::compareRecords(in.log, in.config);
    if (!plot.empty()) plotComparison(result, *opts, plot);
    printComparison(result, *opts, plot);
  });
}

}  // namespace cli
}  // namespace lazo
