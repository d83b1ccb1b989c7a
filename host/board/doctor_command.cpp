// `lazo doctor`: the first contact with a board (a UNO, or the simulated one behind
// `lazo hil --pty`): firmware, Vcc, noise, switch and the circuit, one finding per line.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "firmware/core/board.hpp"
#include "host/board/bench_link.hpp"
#include "host/board/command_options.hpp"
#include "host/board/doctor.hpp"
#include "host/board/serial_port.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/cli/report_output.hpp"
#include "host/text/decimal.hpp"

namespace lazo {
namespace cli {

namespace {

// The Vcc the board reported, null when it said none or no number (its finding says which).
nlohmann::json vccJson(const std::string& field) {
  const auto v = text::parseDecimal(field, false);
  return v ? nlohmann::json(*v) : nlohmann::json();
}

nlohmann::json fitJson(const board::doctor::ModelFit& f) {
  if (!f.valid) return nullptr;
  return {{"K", f.k}, {"T1", f.t1}, {"T2", f.t2}, {"T3", f.t3}, {"rms", f.rms}};
}

nlohmann::json orNull(double v) {
  return v < 0 ? nlohmann::json() : nlohmann::json(v);
}

nlohmann::json reportJson(const std::string& port, const board::DoctorResult& r, double wall) {
  nlohmann::json findings = nlohmann::json::array();
  for (const auto& f : r.findings) {
    findings.push_back(
        {{"step", f.step}, {"level", board::doctor::levelName(f.level)}, {"text", f.text}});
  }
  nlohmann::json plant = nullptr;
  if (r.pulsed) {
    const auto& p = r.plant;
    plant = {{"step", p.step},
             {"moved", p.moved},
             {"jump", p.jump},
             {"single_time_constant", p.singleTimeConstant},
             {"one_time_constant", fitJson(p.one)},
             {"ladder", fitJson(p.two)},
             {"with_zero", fitJson(p.zero)},
             {"open_loop_seconds", r.pulseSeconds}};
  }
  return {{"port", port},
          {"ok", r.ok()},
          {"findings", findings},
          {"firmware", r.version.empty() ? nlohmann::json() : nlohmann::json(r.version)},
          {"reset", r.reset},
          {"vcc", vccJson(r.vcc)},
          {"noise_a2_lsb", orNull(r.noiseA2)},
          {"noise_a1_lsb", orNull(r.noiseA1)},
          {"switch", r.switchReads},
          {"plant", plant},
          {"restored", r.restored},
          {"board_seconds", double(r.samples) * board::kSamplePeriodS},
          {"seconds", wall}};
}

}  // namespace

void addDoctorCommand(CLI::App& app) {
  struct Options {
    std::string port;
    std::vector<std::string> globs;
    double r1 = 0, r2 = 0, c1 = 0, c2 = 0, timeout = 3;
    int baud = int(board::kUartBaud);
    bool json = false;
    CLI::Option* parts[4] = {};
  };
  auto opts = std::make_shared<Options>();
  const plant::RcLadder lab;
  opts->r1 = lab.r1, opts->r2 = lab.r2, opts->c1 = lab.c1, opts->c2 = lab.c2;
  CLI::App* c = app.add_subcommand(
      "doctor",
      "First contact with a board: the lazo firmware and its version, Vcc, the noise on A2 and "
      "A1, the switch on pin 7, then a pulse of u (at most 10 s with the loop open) judged "
      "against an RC ladder; one line per finding that says what to check on the breadboard; "
      "the board is left as it was found. Exit 0 only when all is well");
  board::addPortOptions(*c, opts->port, opts->globs);
  board::addBaudOption(*c, opts->baud, "Baud rate");
  cli::addLadderParts(*c, opts->r1, opts->r2, opts->c1, opts->c2, opts->parts);
  for (CLI::Option* o : opts->parts) {
    o->description(o->get_description() +
                   " (the ladder you built: names the capacitor a single time constant points at)");
  }
  c->add_option("--timeout", opts->timeout, "Wall seconds to wait for each answer or sample")
      ->transform(cli::number(0.01, 3600, "s"))
      ->capture_default_str();
  c->add_flag("--json", opts->json, "Print the findings and the figures as JSON");
  c->callback([opts] {
    const auto start = std::chrono::steady_clock::now();
    std::string note;
    const std::string path =
        opts->port.empty() ? board::choosePort(opts->globs, &note) : opts->port;
    if (!note.empty()) std::fprintf(stderr, "lazo doctor: %s\n", note.c_str());
    board::SerialPort port(path, opts->baud);  // a message of one line when it cannot
    std::fprintf(stderr, "lazo doctor: %s opened (a UNO resets now)\n", path.c_str());
    board::BenchLink link(port, opts->timeout);
    board::DoctorRequest request;
    request.port = path;
    request.parts = {opts->r1, opts->r2, opts->c1, opts->c2};
    const auto seconds = [start] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    request.progress = [&](const std::string& line) {
      std::fprintf(stderr, "lazo doctor: %5.1f s  %s\n", seconds(), line.c_str());
    };
    const board::DoctorResult r = [&] {
      board::InterruptibleWaits waits;
      return board::runDoctor(link, request);
    }();
    const double wall = seconds();
    std::ostringstream text;
    text << "doctor: " << path << "\n";
    size_t problems = 0;
    for (const auto& f : r.findings) {
      problems += f.level == board::doctor::Level::kProblem;
      char level[16];
      std::snprintf(level, sizeof level, "%-8s", board::doctor::levelName(f.level));
      text << "  " << level << f.step << ": " << f.text << "\n";
    }
    char times[160];
    std::snprintf(times, sizeof times,
                  "run time %.1f s (%.1f s of the board's samples; the loop open %.1f s)\n", wall,
                  double(r.samples) * board::kSamplePeriodS, r.pulseSeconds);
    text << times << (problems == 0 ? "all is well\n" : "");
    printReport(opts->json, reportJson(path, r, wall), text.str());
    if (problems > 0) {
      throw std::runtime_error("doctor: " + std::to_string(problems) +
                               (problems == 1 ? " finding" : " findings") +
                               " to check on the breadboard (above)");
    }
  });
}

}  // namespace cli
}  // namespace lazo
