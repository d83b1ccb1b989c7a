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

void addCompareCommand(CLI::App& app) {
  struct Options {
    std::string log, plot, title, firmware, timebase = "auto";
    sim::ControllerOptions controller;
    sim::LadderOptions ladder;
    board::CompareConfig config;
    bool noPlot = false, json = false;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "compare",
      "Replay a logged run's reference (CSV t,r,y,u from `lazo monitor`) through the "
      "simulation and compare per edge: final value, settling time, overshoot");
  c->add_option("log", opts->log, "The logged run, CSV t,r,y,u")
      ->required()
      ->check(cli::inputFile());
  opts->ladder.add(*c, opts->config.base.plant);
  CLI::Option* v1 = c->add_option("--v1", opts->config.base.v1Initial,
                                  "Initial voltage on C1, V (default: the first logged y)")
                        ->transform(cli::number(-10, 10, "V"));
  CLI::Option* v2 = c->add_option("--v2", opts->config.base.v2Initial,
                                  "Initial voltage on C2, V (default: the first logged y)")
                        ->transform(cli::number(-10, 10, "V"));
  opts->controller.add(*c);
  c->add_option("--timebase", opts->timebase,
                "Time of each logged line: host (its t), samples (its sample k on the board's "
                "0.1 s grid, or 0.1 s per line in a log without k), auto (host "
                "unless the lines are not 0.1 s apart)")
      ->check(CLI::IsMember({"auto", "host", "samples"}))
      ->capture_default_str();
  c->add_flag("--hil", opts->config.hil, "Simulate with the real .hex in simavr, not host-native");
  c->add_option("--firmware", opts->firmware,
                "The image whose controller record is compared (default: this build's lazo.hex); "
                "with --hil, the image run in simavr")
      ->check(cli::inputFile(1 << 20));
  c->add_option("--plot", opts->plot, "Overlay PNG (default: LOG's name with .compare.png)")
      ->check(cli::outputFile());
  c->add_flag("--no-plot", opts->noPlot, "Do not write the PNG");
  c->add_option("--title", opts->title, "Plot title")->check(cli::plotTitle());
  c->add_flag("--json", opts->json, "Print the comparison as JSON");
  c->add_option("--edge-threshold", opts->config.edgeThreshold,
                "Reference change that starts an edge, V")
      ->transform(cli::number(0.01, 5, "V"))
      ->capture_default_str();
  c->callback([opts, v1, v2] {
    board::CompareConfig config = opts->config;
    const std::string plot = opts->noPlot         ? ""
                             : opts->plot.empty() ? defaultPlotFor(opts->log)
                                                  : opts->plot;
    if (!plot.empty()) cli::requireOutputFile("--plot", plot);
    plot::requireImagePath("--plot", plot);
    config.base.plantSource = opts->ladder.resolve(config.base.plant);
    config.firmware = opts->firmware.empty() ? hil::defaultFirmwarePath() : opts->firmware;
    config.base.image =
        record::requireDescriptor(record::readFirmwareImage(config.firmware)).defaults;
    config.base.saved = opts->controller.resolve(config.base.image);
    config.controllerGiven = config.base.saved.has_value();
    const telemetry::Table table = telemetry::readCsv(opts->log);
    if (!config.controllerGiven) {
      // A board's recording names the controller it ran.
      config.base.saved = board::recordedSettings(table.comments, opts->log, config.base.image,
                                                  config.controllerNote);
      config.controllerGiven = config.base.saved.has_value();
    }
    config.timebase = board::timebaseFromName(opts->timebase);
    config.initialGiven = v1->count() > 0 || v2->count() > 0;
    if (config.initialGiven && v1->count() == 0) config.base.v1Initial = config.base.v2Initial;
    if (config.initialGiven && v2->count() == 0) config.base.v2Initial = config.base.v1Initial;
    config.base.plant.validate();
    const auto log = telemetry::recordsFromTable(table, opts->log);
    if (!log.empty()) {
      // The simulation replays the whole log: at most a day of it.
      cli::requireWork((log.back().t - log.front().t) / board::kSamplePeriodS,
                       sim::kMaxDurationS / board::kSamplePeriodS,
                       opts->log + ": its time span in 0.1-s samples", "at most 86400 s");
    }
    const board::Comparison result = board::compareRecords(log, config);
    if (!plot.empty()) {
      sim::plotTelemetry(
          {{result.measured, "measured"},
           {result.simulated, "simulated (" + result.simulation + ")"}},
          plot,
          opts->title.empty()
              ? "lazo compare: " + std::filesystem::path(opts->log).filename().string() +
                    " against the " + result.simulation + " run, " +
                    record::describe(result.scenario.settings().controller)
              : opts->title);
    }
    if (opts->json) {
      nlohmann::json j = board::comparisonToJson(result);
      j["log"] = opts->log;
      j["plot"] = plot;
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::printf("%s", board::formatComparison(result, opts->log).c_str());
    if (!plot.empty()) std::printf("wrote %s\n", plot.c_str());
  });
}

}  // namespace cli
}  // namespace lazo
