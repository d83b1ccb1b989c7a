// `lazo monitor`: the board's telemetry into a CSV, the seed's bench run (001, Figs. 10 and 12).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "firmware/core/reference.hpp"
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

namespace {

struct MonitorOptions {
  board::MonitorConfig config;
  std::string plot, title, timebase = "auto";
  bool json = false, status = false, noStatus = false, commands = false, plain = false;
  double edgeThreshold = core::kEdgeStepVolts;
};

void addMonitorOptions(CLI::App& c, MonitorOptions& o) {
  board::addPortOptions(c, o.config.port, o.config.portGlobs);
  board::addBaudOption(c, o.config.baud, "Telemetry baud rate");
  c.add_option("--csv", o.config.csv,
               "CSV output t,r,y,u (t: host s since the first byte); FILE.part while running")
      ->check(cli::outputFile())
      ->capture_default_str();
  c.add_option("--rejected", o.config.rejected,
               "Where lines that do not parse are kept (default: the CSV's name with "
               ".rejected.txt)")
      ->check(cli::outputFile());
  c.add_option("--duration", o.config.duration, "Stop after this many seconds (host clock)")
      ->transform(cli::number(0.1, 1e7, "s"));
  c.add_option("--lines", o.config.maxLines,
               "Stop once this many lines (parsed or not) have arrived")
      ->check(cli::integer(1, 1000000000));
  c.add_flag("--reconnect", o.config.reconnect,
             "When the port vanishes (unplugged), wait for it and go on instead of stopping");
  c.add_option("--plot", o.plot, "Also write a PNG in the lab's layout (Fig. 12)")
      ->check(cli::outputFile());
  c.add_option("--title", o.title, "Plot title")->check(cli::plotTitle());
  c.add_flag("--status", o.status, "Show the live status line even when stderr is no tty");
  c.add_flag("--no-status", o.noStatus, "No live status line");
  c.add_flag("--json", o.json, "Print the summary and metrics as JSON");
  c.add_flag("--commands", o.commands,
             "Send the lines read from stdin to the board (bench-link commands, typed or piped) "
             "while recording; replies and sent lines are logged beside the rejected lines");
  c.add_flag("--plain", o.plain,
             "Leave the board's telemetry format alone (by default a board that sends plain "
             "lines is switched to checked ones, `tm checked`, so that dropped and corrupted "
             "lines are counted, and back to plain at the end)");
  c.add_option("--timebase", o.timebase,
               "Time of each line for the metrics and the plot: host (when it arrived), samples "
               "(its sample on the board's 0.1 s grid: a lost checked line leaves a gap), auto "
               "(host unless the lines are not "
               "0.1 s apart: a paced simulator, or lines that came in a burst). The CSV keeps "
               "host time")
      ->check(CLI::IsMember({"auto", "host", "samples"}))
      ->capture_default_str();
  c.add_option("--edge-threshold", o.edgeThreshold, "Reference change that starts an edge, V")
      ->transform(cli::number(0.01, 5, "V"))
      ->capture_default_str();
}

/// The run's settings from the options, every output path checked before the port opens.
board::MonitorConfig monitorConfigFor(const MonitorOptions& o) {
  board::MonitorConfig config = o.config;
  config.checked = !o.plain;
  const std::string rejected =
      config.rejected.empty() ? board::rejectedPathFor(config.csv) : config.rejected;
  cli::requireOutputFile("--csv", config.csv);
  cli::requireOutputFile("--rejected", rejected);
  cli::requireDistinctOutputs({{"--csv", config.csv},
                               {"--rejected", rejected},
                               {"--plot", o.plot},
                               {"the journal (--csv + .part)", config.csv + ".part"}});
  plot::requireImagePath("--plot", o.plot);
  if (o.noStatus) config.status = board::MonitorConfig::Status::kOff;
  if (o.status) config.status = board::MonitorConfig::Status::kOn;
  if (o.commands) config.commandFd = 0;
  return config;
}

/// What a finished recording shows: its lines on the chosen timebase, their edges, and what the
/// board said about itself.
struct MonitorSummary {
  board::MonitorResult run;
  board::Retimed timed;
  std::vector<sim::Edge> edges;
  std::string controller;     ///< the law the board said it runs; "" when it did not
  std::optional<double> vcc;  ///< the supply it measured, V
  bool plotted = false;
  std::string nothingParsed;    ///< the error when no line parsed
  std::string rejectedWritten;  ///< the reject file, when written
  std::string gapsNote;         ///< why dropped lines were not counted; "" when they were
  std::string dropped;          ///< the dropped lines, as text
};

MonitorSummary summarize(const MonitorOptions& o, const board::MonitorConfig& config,
                         const board::MonitorResult& result, const board::Recorder& recorder) {
  MonitorSummary s;
  s.run = result;
  const auto& telemetry = recorder.telemetry();
  s.timed = board::retime(telemetry.records, board::timebaseFromName(o.timebase));
  s.edges = sim::findEdges(s.timed.records, o.edgeThreshold);
  // The law the board runs, as far as it said (its state at a start or on "?", its
  // acknowledgements): a log of numbers alone does not say.
  s.controller = telemetry.lastSaid("loop");
  const std::string law = telemetry.lastSaid(
      s.controller.find("ctl=state-feedback") != std::string::npos ? "sf" : "pi");
  if (!law.empty()) s.controller += (s.controller.empty() ? "" : "; ") + law;
  // The supply the board measured (vcc= on its #out line): the volts it prints are volts of a
  // 5.00 V supply, ratiometric; a real volt is the printed one times Vcc / 5.
  const std::string out = telemetry.lastSaid("out");
  if (!out.empty()) {
    const auto fields = telemetry::replyFields("#" + out);
    const auto v = fields.find("vcc");
    if (v != fields.end()) s.vcc = cli::parseNumber(v->second);
  }
  s.plotted = !o.plot.empty() && !telemetry.records.empty();
  s.nothingParsed =
      "nothing parsed in " + std::to_string(result.bytes) +
      " bytes: is the board running the lazo firmware, at " + std::to_string(config.baud) +
      " baud? No CSV or plot written" +
      (recorder.wroteRejected() ? "; the lines received are in " + recorder.rejectedPath() : "");
  s.rejectedWritten = recorder.wroteRejected() ? recorder.rejectedPath() : "";
  // Counted from the sample numbers of checked lines; plain lines have none to count from.
  s.gapsNote = telemetry.whyGapsNotMeasured();
  s.dropped = s.gapsNote.empty() ? telemetry.droppedText()
                                 : "dropped lines not measured (" + s.gapsNote + ")";
  return s;
}

void plotRecording(const MonitorSummary& s, const MonitorOptions& o) {
  sim::plotTelemetry({{s.timed.records, "board"}}, o.plot,
                     o.title.empty() ? "lazo monitor: " + s.run.port +
                                           (s.controller.empty() ? "" : ", " + s.controller)
                                     : o.title);
}

nlohmann::json summaryJson(const MonitorSummary& s, const MonitorOptions& o,
                           const board::Recorder& recorder) {
  const auto& telemetry = recorder.telemetry();
  const nlohmann::json linesDropped =
      s.gapsNote.empty() ? nlohmann::json(telemetry.sequenceGaps()) : nlohmann::json();
  nlohmann::json j = {
      {"port", s.run.port},
      {"ended", s.run.ended},
      {"duration", s.run.seconds},
      {"bytes", s.run.bytes},
      {"bytes_dropped_at_open", s.run.droppedAtOpen},
      {"reconnects", s.run.reconnects},
      {"lines", telemetry.records.size()},
      {"lines_malformed", telemetry.rejected.size()},
      {"lines_cut_off", recorder.partialLines()},
      {"lines_dropped", linesDropped},
      {"replies", telemetry.replies.size()},
      {"replies_rejected", telemetry.rejectedReplies},
      {"commands_sent", recorder.commandsSent()},
      {"controller", s.controller},
      {"controllers", board::controllersToJson(board::recordedControllers(telemetry.replies))},
      {"vcc", s.vcc ? nlohmann::json(*s.vcc) : nlohmann::json()},
      {"timebase", board::timebaseName(s.timed.timebase)},
      {"files",
       {{"csv", recorder.wroteCsv() ? recorder.csvPath() : ""},
        {"rejected", s.rejectedWritten},
        {"plot", s.plotted ? o.plot : ""}}}};
  if (!s.gapsNote.empty()) j["lines_dropped_not_measured"] = s.gapsNote;
  j["edges"] = nlohmann::json::array();
  for (const auto& e : s.edges) j["edges"].push_back(sim::edgeToJson(e));
  return j;
}

/// The summary line; then, when a line parsed, the controller, the supply, the edges and the
/// files written (else the reject file's name and the error).
void printSummary(const MonitorSummary& s, const MonitorOptions& o,
                  const board::Recorder& recorder) {
  const auto& telemetry = recorder.telemetry();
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
              s.run.port.c_str(), telemetry.records.size(), telemetry.rejected.size(),
              badReplies.c_str(), partial.c_str(), s.dropped.c_str(),
              static_cast<unsigned long long>(s.run.bytes), s.run.seconds, s.run.ended.c_str());
  if (telemetry.records.empty()) {
    if (!s.rejectedWritten.empty()) std::printf("wrote %s\n", s.rejectedWritten.c_str());
    throw std::runtime_error(s.nothingParsed);
  }
  std::printf("controller: %s\n", s.controller.empty()
                                      ? "the board did not say (no state line in the log: it sends "
                                        "its state at a start, and `?` asks for it)"
                                      : (s.controller + " (the board's last word on it)").c_str());
  if (s.vcc) {
    std::printf(
        "supply: Vcc %.2f V as the board measured it; the volts it prints (the CSV, the "
        "edges) are those of a 5.00 V supply (real volts: x %.3f)\n",
        *s.vcc, *s.vcc / board::kSupplyVolts);
  } else {
    std::printf(
        "supply: the board did not say its Vcc (older firmware, or no state line): "
        "volts of a 5.00 V supply\n");
  }
  std::printf("%s",
              sim::formatEdgeTable(s.edges, sim::Basis::kTelemetry, nullptr, "board").c_str());
  std::printf("wrote %s%s%s%s%s\n", recorder.csvPath().c_str(),
              s.rejectedWritten.empty() ? "" : ", ", s.rejectedWritten.c_str(),
              s.plotted ? ", " : "", s.plotted ? o.plot.c_str() : "");
}

}  // namespace

void addMonitorCommand(CLI::App& app) {
  auto opts = std::make_shared<MonitorOptions>();
  CLI::App* c =
      app.add_subcommand("monitor",
                         "Record the board's telemetry (9600 baud) to a CSV t,r,y,u with a host "
                         "timestamp; Ctrl-C ends it and prints per-edge metrics");
  addMonitorOptions(*c, *opts);
  c->callback([opts] {
    const board::MonitorConfig config = monitorConfigFor(*opts);
    board::Recorder recorder(config.csv, config.rejected);
    const board::MonitorResult result = board::runMonitor(config, recorder);
    const MonitorSummary s = summarize(*opts, config, result, recorder);
    if (!s.timed.note.empty()) std::fprintf(stderr, "monitor: %s\n", s.timed.note.c_str());
    if (s.plotted) plotRecording(s, *opts);
    if (opts->json) {
      std::cout << summaryJson(s, *opts, recorder).dump(2) << "\n";
      if (recorder.telemetry().records.empty()) throw std::runtime_error(s.nothingParsed);
      return;
    }
    printSummary(s, *opts, recorder);
  });
}

}  // namespace cli
}  // namespace lazo
