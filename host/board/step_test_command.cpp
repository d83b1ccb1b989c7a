// `lazo step-test`: an open-loop step test on a running board and Chen's fit of its response.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "firmware/core/board.hpp"
#include "host/board/bench_link.hpp"
#include "host/board/command_options.hpp"
#include "host/board/serial_port.hpp"
#include "host/board/step_test.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/cli/report_output.hpp"
#include "host/io/atomic_file.hpp"
#include "host/plot/plot.hpp"
#include "host/telemetry/csv.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace cli {

namespace {

void plotFit(const board::StepTestResult& r, const std::string& path, const std::string& port) {
  const auto& f = r.fit;
  std::vector<double> ts(r.t.begin() + long(f.step.onset), r.t.begin() + long(f.step.end));
  plot::Figure fig;
  fig.title = "lazo step-test on " + port + ": Chen three-point fit";
  plot::Panel y = plot::makePanel("output y (V)", "t (s)", "");
  y.series.push_back({r.t, r.y, "measured y", "-", false, "tab:blue"});
  y.series.push_back({ts, f.model, "Chen model", "--", false, "tab:red"});
  for (int i = 1; i <= 3; ++i) {
    y.vlines.push_back({{"x", f.step.t0 + i * f.estimate.t1},
                        {"label", i == 1 ? "t1, 2t1, 3t1" : ""},
                        {"style", ":"}});
  }
  plot::Panel u = plot::makePanel("input u (V)", "t (s)", "");
  u.series.push_back({r.t, r.u, "manual u", "-", true, "tab:green"});
  fig.panels = {y, u};
  plot::render(fig, path);
}

struct StepTestOptions {
  std::string port, output = "out/step-test.json", csv, plot;
  std::vector<std::string> globs;
  board::StepTestRequest request;
  double timeout = 3, stillPercent = 0.1;
  int baud = int(board::kUartBaud);
  bool json = false;
};

void addStepTestOptions(CLI::App& c, StepTestOptions& o) {
  board::addPortOptions(c, o.port, o.globs);
  board::addBaudOption(c, o.baud, "Baud rate");
  c.add_option("--from", o.request.from, "Manual output before the step, V (0..5)")
      ->transform(cli::number(0, 5, "V"))
      ->required();
  c.add_option("--to", o.request.to, "Manual output after the step, V (0..5)")
      ->transform(cli::number(0, 5, "V"))
      ->required();
  c.add_option("--settle", o.request.settle,
               "The shortest hold at --from, s (and the shortest window of its slope)")
      ->transform(cli::number(0.1, 3600, "s"))
      ->capture_default_str();
  c.add_option("--still", o.stillPercent,
               "Still at --from: the slope times the time constant estimated from the hold "
               "(what is left to move) below this % of the step")
      ->transform(cli::number(0.001, 50, "%"))
      ->capture_default_str();
  c.add_option("--max-hold", o.request.maxHold, "Give up when not settled after this, s")
      ->transform(cli::number(0.1, 86400, "s"))
      ->capture_default_str();
  c.add_option("--record", o.request.record,
               "Seconds recorded after the step (about 8 slow time constants)")
      ->transform(cli::number(2, 3600, "s"))
      ->capture_default_str();
  c.add_option("--timeout", o.timeout, "Wall seconds to wait for each answer or sample")
      ->transform(cli::number(0.01, 3600, "s"))
      ->capture_default_str();
  c.add_option("--output,-o", o.output, "The model JSON")
      ->check(cli::outputFile())
      ->capture_default_str();
  c.add_option("--csv", o.csv, "CSV of the step: t,u,y,model (t: the board's samples)")
      ->check(cli::outputFile());
  c.add_option("--plot", o.plot, "PNG of the data against the fit")->check(cli::outputFile());
  c.add_flag("--json", o.json, "Print the model JSON");
}

/// The request from the options; everything that can be refused is, before the port opens
/// (that resets a UNO).
board::StepTestRequest stepTestRequestFor(const StepTestOptions& o) {
  board::StepTestRequest request = o.request;
  request.still = o.stillPercent / 100;
  board::checkStepTestRequest(request);
  cli::requireOutputFile("--output", o.output);
  if (!o.csv.empty()) cli::requireOutputFile("--csv", o.csv);
  if (!o.plot.empty()) cli::requireOutputFile("--plot", o.plot);
  plot::requireImagePath("--plot", o.plot);
  cli::requireDistinctOutputs({{"--output", o.output}, {"--csv", o.csv}, {"--plot", o.plot}});
  return request;
}

/// The step as recorded beside the fit: t,u,y,model (the model is y0 outside the fitted span).
telemetry::Table stepTable(const board::StepTestResult& r) {
  telemetry::Table table{{"t", "u", "y", "model"}, std::vector<std::vector<double>>(4)};
  for (size_t i = 0; i < r.t.size(); ++i) {
    const bool fitted = i >= r.fit.step.onset && i < r.fit.step.end;
    table.columns[0].push_back(r.t[i]);
    table.columns[1].push_back(r.u[i]);
    table.columns[2].push_back(r.y[i]);
    table.columns[3].push_back(fitted ? r.fit.model[i - r.fit.step.onset] : r.fit.step.y0);
  }
  table.comments = board::controllerComments(r.controllers);
  return table;
}

std::string stepTestText(const board::StepTestResult& r, const std::string& path) {
  const auto& e = r.fit.estimate;
  using text::formatNumber;
  std::ostringstream text;
  text << "step-test: " << path << ": u " << formatNumber(r.fit.step.u0) << " -> "
       << formatNumber(r.fit.step.u0 + r.fit.step.amplitude) << " V (held "
       << formatNumber(r.holdSeconds, 3)
       << " s until still: " << formatNumber(r.stillness.left * 1e3, 3)
       << " mV left to move in a time constant of " << formatNumber(r.stillness.tau, 3) << " s"
       << (r.stillness.estimated ? "" : " (the time held: no decay measurable)") << "), y "
       << formatNumber(r.fit.step.y0) << " -> " << formatNumber(r.fit.step.yFinal)
       << " V; restored: " << r.restoreCommand << "\n  G(s) = " << formatNumber(r.fit.k) << " ("
       << formatNumber(e.tau3) << " s + 1) / ((" << formatNumber(e.tau1) << " s + 1)("
       << formatNumber(e.tau2) << " s + 1));  poles " << formatNumber(-1 / e.tau1) << ", "
       << formatNumber(-1 / e.tau2) << " 1/s; t1 = " << formatNumber(e.t1) << " s; fit RMS "
       << formatNumber(100 * r.fit.rmsRelative, 3) << " % of the response\n";
  return text.str();
}

}  // namespace

void addStepTestCommand(CLI::App& app) {
  auto opts = std::make_shared<StepTestOptions>();
  CLI::App* c = app.add_subcommand(
      "step-test",
      "Open-loop step test on a running board: manual u = --from until the output settles, a "
      "step to --to, the response recorded, the previous mode restored; Chen's fit of the step "
      "saved as the plant model that `lazo design --plant FILE` takes");
  addStepTestOptions(*c, *opts);
  c->callback([opts] {
    const board::StepTestRequest request = stepTestRequestFor(*opts);
    const std::string path = opts->port.empty() ? board::choosePort(opts->globs) : opts->port;
    board::SerialPort port(path, opts->baud);
    board::BenchLink link(port, opts->timeout);
    const board::StepTestResult r = [&] {
      board::InterruptibleWaits waits;
      return board::runStepTest(link, request);
    }();
    nlohmann::json j = board::modelJson(r);
    j["port"] = path;
    if (!opts->csv.empty()) {
      telemetry::writeCsv(opts->csv, stepTable(r), 10);
      j["csv"] = opts->csv;
    }
    if (!opts->plot.empty()) {
      plotFit(r, opts->plot, path);
      j["plot"] = opts->plot;
    }
    io::writeFileAtomically(opts->output, j.dump(2) + "\n");
    printReport(opts->json, j, stepTestText(r, path), {opts->output, opts->csv, opts->plot});
  });
}

}  // namespace cli
}  // namespace lazo
