// `lazo monitor`: the board's telemetry into a CSV, the seed's bench run (001, Figs. 10 and 12).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "host/board/command_options.hpp"
#include "host/board/compare.hpp"
#include "host/board/monitor.hpp"
#include "host/board/recorded_controller.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/plot/plot.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/telemetry_plot.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace cli {

void addMonitorCommand(CLI::App& app) {
  struct Options {
    board::MonitorConfig config;
    std::string plot, title, timebase = "auto";
    bool json = false, status = false, noStatus = false, commands = false, plain = false;
    double edgeThreshold = 0.2;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* c =
      app.add_subcommand("monitor",
                         "Record the board's telemetry (9600 baud) to a CSV t,r,y,u with a host "
                         "timestamp; Ctrl-C ends it and prints per-edge metrics");
  board::addPortOptions(*c, opts->config.port, opts->config.portGlobs);
  board::addBaudOption(*c, opts->config.baud, "Telemetry baud rate");
  c->add_option("--csv", opts->config.csv,
                "CSV output t,r,y,u (t: host s since the first byte); FILE.part while running")
      ->check(cli::outputFile())
      ->capture_default_str();
  c->add_option("--rejected", opts->config.rejected,
                "Where lines that do not parse are kept (default: the CSV's name with "
                ".rejected.txt)")
      ->check(cli::outputFile());
  c->add_option("--duration", opts->config.duration, "Stop after this many seconds (host clock)")
      ->transform(cli::number(0.1, 1e7, "s"));
  c->add_option("--lines", opts->config.maxLines,
                "Stop once this many lines (parsed or not) have arrived")
      ->check(cli::integer(1, 1000000000));
  c->add_flag("--reconnect", opts->config.reconnect,
              "When the port vanishes (unplugged), wait for it and go on instead of stopping");
  c->add_option("--plot", opts->plot, "Also write a PNG in the lab's layout (Fig. 12)")
      ->check(cli::outputFile());
  c->add_option("--title", opts->title, "Plot title")->check(cli::plotTitle());
  c->add_flag("--status", opts->status, "Show the live status line even when stderr is no tty");
  c->add_flag("--no-status", opts->noStatus, "No live status line");
  c->add_flag("--json", opts->json, "Print the summary and metrics as JSON");
  c->add_flag("--commands", opts->commands,
              "Send the lines read from stdin to the board (bench-link commands, typed or piped) "
              "while recording; replies and sent lines are logged beside the rejected lines");
  c->add_flag("--plain", opts->plain,
              "Leave the board's telemetry format alone (by default a board that sends plain "
              "lines is switched to checked ones, `tm checked`, so that dropped and corrupted "
              "lines are counted, and back to plain at the end)");
  c->add_option("--timebase", opts->timebase,
                "Time of each line for the metrics and the plot: host (when it arrived), samples "
                "(its sample on the board's 0.1 s grid: a lost checked line leaves a gap), auto "
                "(host unless the lines are not "
                "0.1 s apart: a paced simulator, or lines that came in a burst). The CSV keeps "
                "host time")
      ->check(CLI::IsMember({"auto", "host", "samples"}))
      ->capture_default_str();
  c->add_option("--edge-threshold", opts->edgeThreshold, "Reference change that starts an edge, V")
      ->transform(cli::number(0.01, 5, "V"))
      ->capture_default_str();
  c->callback([opts] {
    board::MonitorConfig config = opts->config;
    config.checked = !opts->plain;
    const std::string rejected =
        config.rejected.empty() ? board::rejectedPathFor(config.csv) : config.rejected;
    cli::requireOutputFile("--csv", config.csv);
    cli::requireOutputFile("--rejected", rejected);
    cli::requireDistinctOutputs({{"--csv", config.csv},
                                 {"--rejected", rejected},
                                 {"--plot", opts->plot},
                                 {"the journal (--csv + .part)", config.csv + ".part"}});
    plot::requireImagePath("--plot", opts->plot);
    if (opts->noStatus) config.status = board::MonitorConfig::Status::kOff;
    if (opts->status) config.status = board::MonitorConfig::Status::kOn;
    if (opts->commands) config.commandFd = 0;
    board::Recorder recorder(config.csv, config.rejected);
    const board::MonitorResult result = board::runMonitor(config, recorder);
    const auto& telemetry = recorder.telemetry();
    const board::Retimed timed =
        board::retime(telemetry.records, board::timebaseFromName(opts->timebase));
    if (!timed.note.empty()) std::fprintf(stderr, "monitor: %s\n", timed.note.c_str());
    const auto edges = sim::findEdges(timed.records, opts->edgeThreshold);
    // The law the board runs, as far as it said (its state at a start or on "?", its
    // acknowledgements): a log of numbers alone does not say.
    std::string controller = telemetry.lastSaid("loop");
    const std::string law = telemetry.lastSaid(
        controller.find("ctl=state-feedback") != std::string::npos ? "sf" : "pi");
    if (!law.empty()) controller += (controller.empty() ? "" : "; ") + law;
    // The supply the board measured (vcc= on its #out line): the volts it prints are volts of a
    // 5.00 V supply, ratiometric; a real volt is the printed one times Vcc / 5.
    std::optional<double> vcc;
    const std::string out = telemetry.lastSaid("out");
    if (!out.empty()) {
      const auto fields = telemetry::replyFields("#" + out);
      const auto v = fields.find("vcc");
      if (v != fields.end()) vcc = cli::parseNumber(v->second);
    }
    const bool plotted = !opts->plot.empty() && !telemetry.records.empty();
    const std::string nothingParsed =
        "nothing parsed in " + std::to_string(result.bytes) +
        " bytes: is the board running the lazo firmware, at " + std::to_string(config.baud) +
        " baud? No CSV or plot written" +
        (recorder.wroteRejected() ? "; the lines received are in " + recorder.rejectedPath() : "");
    if (plotted) {
      sim::plotTelemetry({{timed.records, "board"}}, opts->plot,
                         opts->title.empty() ? "lazo monitor: " + result.port +
                                                   (controller.empty() ? "" : ", " + controller)
                                             : opts->title);
    }
    const std::string rejectedWritten = recorder.wroteRejected() ? recorder.rejectedPath() : "";
    // Counted from the sample numbers of checked lines; plain lines have none to count from.
    const std::string gapsNote = telemetry.whyGapsNotMeasured();
    const std::string dropped = gapsNote.empty() ? telemetry.droppedText()
                                                 : "dropped lines not measured (" + gapsNote + ")";
    if (opts->json) {
      const nlohmann::json linesDropped =
          gapsNote.empty() ? nlohmann::json(telemetry.sequenceGaps()) : nlohmann::json();
      nlohmann::json j = {
          {"port", result.port},
          {"ended", result.ended},
          {"duration", result.seconds},
          {"bytes", result.bytes},
          {"bytes_dropped_at_open", result.droppedAtOpen},
          {"reconnects", result.reconnects},
          {"lines", telemetry.records.size()},
          {"lines_malformed", telemetry.rejected.size()},
          {"lines_cut_off", recorder.partialLines()},
          {"lines_dropped", linesDropped},
          {"replies", telemetry.replies.size()},
          {"replies_rejected", telemetry.rejectedReplies},
          {"commands_sent", recorder.commandsSent()},
          {"controller", controller},
          {"controllers", board::controllersToJson(board::recordedControllers(telemetry.replies))},
          {"vcc", vcc ? nlohmann::json(*vcc) : nlohmann::json()},
          {"timebase", board::timebaseName(timed.timebase)},
          {"files",
           {{"csv", recorder.wroteCsv() ? recorder.csvPath() : ""},
            {"rejected", rejectedWritten},
            {"plot", plotted ? opts->plot : ""}}}};
      if (!gapsNote.empty()) j["lines_dropped_not_measured"] = gapsNote;
      j["edges"] = nlohmann::json::array();
      for (const auto& e : edges) j["edges"].push_back(sim::edgeToJson(e));
      std::cout << j.dump(2) << "\n";
      if (telemetry.records.empty()) throw std::runtime_error(nothingParsed);
      return;
    }
    const std::string partial =
        recorder.partialLines() > 0
            ? ", " + std::to_string(recorder.partialLines()) + " cut off by the end"
            : "";
    // Of the malformed lines, the replies refused (a check that failed, or none in checked mode).
    const std::string badReplies =
        telemetry.rejectedReplies > 0
            ? " of which " + std::to_string(telemetry.rejectedReplies) + " replies"
            : "";
    std::printf("monitor: %s, %zu lines (%zu malformed%s%s, %s), %llu bytes in %.1f s; ended: %s\n",
                result.port.c_str(), telemetry.records.size(), telemetry.rejected.size(),
                badReplies.c_str(), partial.c_str(), dropped.c_str(),
                static_cast<unsigned long long>(result.bytes), result.seconds,
                result.ended.c_str());
    if (telemetry.records.empty()) {
      if (!rejectedWritten.empty()) std::printf("wrote %s\n", rejectedWritten.c_str());
      throw std::runtime_error(nothingParsed);
    }
    std::printf("controller: %s\n",
                controller.empty() ? "the board did not say (no state line in the log: it sends "
                                     "its state at a start, and `?` asks for it)"
                                   : (controller + " (the board's last word on it)").c_str());
    if (vcc) {
      std::printf(
          "supply: Vcc %.2f V as the board measured it; the volts it prints (the CSV, the "
          "edges) are those of a 5.00 V supply (real volts: x %.3f)\n",
          *vcc, *vcc / board::kSupplyVolts);
    } else {
      std::printf(
          "supply: the board did not say its Vcc (older firmware, or no state line): "
          "volts of a 5.00 V supply\n");
    }
    std::printf("%s",
                sim::formatEdgeTable(edges, sim::Basis::kTelemetry, nullptr, "board").c_str());
    std::printf("wrote %s%s%s%s%s\n", recorder.csvPath().c_str(),
                rejectedWritten.empty() ? "" : ", ", rejectedWritten.c_str(), plotted ? ", " : "",
                plotted ? opts->plot.c_str() : "");
  });
}

}  // namespace cli
}  // namespace lazo
