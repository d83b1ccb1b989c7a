// `lazo hil`: the real firmware image in simavr against the simulated RC plant (the main job).
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "host/cli/commands.hpp"
#include "host/hil/hil_timing.hpp"
#include "host/hil/pty_bridge.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/sim/host_run.hpp"
#include "host/sim/run_outputs.hpp"

namespace lazo {
namespace cli {

namespace {

// "T:TEXT" of --inject-garbage, TEXT with C escapes (\n \r \t \\ \xNN) so a test can inject
// binary noise and line ends.
hil::Event garbageEvent(const std::string& spec) {
  const auto colon = spec.find(':');
  size_t used = 0;
  double t = -1;
  try {
    t = std::stod(spec.substr(0, colon), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (colon == std::string::npos || used != colon || !(t >= 0) || colon + 1 >= spec.size()) {
    throw std::invalid_argument("--inject-garbage: '" + spec + "' is not T:TEXT (T in s, >= 0)");
  }
  std::string bytes;
  for (size_t i = colon + 1; i < spec.size(); ++i) {
    if (spec[i] != '\\' || i + 1 >= spec.size()) {
      bytes += spec[i];
      continue;
    }
    const char e = spec[++i];
    if (e == 'n') {
      bytes += '\n';
    } else if (e == 'r') {
      bytes += '\r';
    } else if (e == 't') {
      bytes += '\t';
    } else if (e == '\\') {
      bytes += '\\';
    } else if (e == 'x' && i + 2 < spec.size() && std::isxdigit((unsigned char)spec[i + 1]) &&
               std::isxdigit((unsigned char)spec[i + 2])) {
      bytes += char(std::stoi(spec.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      throw std::invalid_argument("--inject-garbage: unknown escape '\\" + std::string(1, e) +
                                  "' in '" + spec + "' (use \\n \\r \\t \\\\ \\xNN)");
    }
  }
  return {hil::Event::Kind::kInjectBytes, t, bytes};
}

}  // namespace

void addHilCommand(CLI::App& app) {
  struct Options {
    sim::ScenarioOptions scenario;
    sim::RunOutputs outputs{"out/hil"};
    std::string firmware, vcd;
    bool noCompare = false, pty = false;
    double pace = 1.0, silence = 1.0;
    std::string ptyLink;
    std::vector<std::string> garbage;
    std::vector<double> resets;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "hil",
      "Run the real firmware (.hex) in simavr against the simulated RC plant: the seed's "
      "square-wave experiment by default, compared with the host-native run and the seed");
  opts->scenario.add(*c);
  opts->outputs.add(*c);
  c->add_option("--firmware", opts->firmware,
                "Firmware image (.hex or .elf); default: this build's, for --anti-windup");
  c->add_option("--vcd", opts->vcd, "Write a VCD trace (PD6, ADC triggers, UART, PD7) for GTKWave");
  c->add_flag("--no-compare", opts->noCompare, "Skip the host-native run of the same scenario");
  c->add_option("--silence-limit", opts->silence,
                "Simulated seconds without a UART byte that count as a hung firmware")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_flag("--pty", opts->pty,
              "Expose the simulated UNO's UART as a pseudo-terminal, paced to wall time");
  c->add_option("--pace", opts->pace, "With --pty: simulated seconds per wall second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--pty-link", opts->ptyLink, "With --pty: also make this symlink to the pty");
  c->add_option("--inject-garbage", opts->garbage,
                "T:TEXT: mix TEXT (escapes \\n \\r \\t \\xNN) into the UART stream at T s, as "
                "line noise would (repeatable)");
  c->add_option("--reset-at", opts->resets, "Reset the simulated UNO at T s (repeatable)")
      ->check(CLI::NonNegativeNumber);
  c->callback([opts] {
    const sim::Scenario scenario = opts->scenario.resolve();
    hil::HilConfig config = hil::hilConfigFor(scenario, opts->firmware);
    config.vcdPath = opts->vcd;
    config.silenceLimit = opts->silence;
    for (const auto& spec : opts->garbage) config.events.push_back(garbageEvent(spec));
    for (double t : opts->resets) config.events.push_back({hil::Event::Kind::kReset, t, ""});
    // The harness takes events in time order.
    std::stable_sort(config.events.begin(), config.events.end(),
                     [](const hil::Event& a, const hil::Event& b) { return a.t < b.t; });
    std::unique_ptr<hil::PtyBridge> bridge;
    if (opts->pty) {
      bridge = std::make_unique<hil::PtyBridge>(opts->ptyLink);
      std::printf("pty: %s (9600 baud telemetry, %.3gx real time)\n", bridge->name().c_str(),
                  opts->pace);
      std::fflush(stdout);
      config.pace = opts->pace;
      config.onUartByte = [b = bridge.get()](char c, double) { b->write(c); };
    }
    const hil::HilResult hil = hil::runHil(config);

    sim::RunSummary run;
    run.kind = "simavr";
    run.scenario = scenario;
    run.telemetry = &hil.telemetry;
    run.simulatedSeconds = hil.simulatedSeconds();
    run.wallSeconds = hil.wallSeconds;
    const auto sampling = hil::periodStats(hil.outputSampleCycles, 100000.0);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "firmware: %s\nsampling (A2 conversion starts): %zu periods, %.3f..%.3f us, "
                  "largest deviation from the 100 ms grid %.3f us\n",
                  config.firmware.c_str(), sampling.periods, sampling.minUs, sampling.maxUs,
                  sampling.maxDeviationUs);
    run.extraText = buf;
    run.extra = {{"firmware", config.firmware},
                 {"cycles", hil.cycles},
                 {"sampling_periods", sampling.periods},
                 {"sampling_period_min_us", sampling.minUs},
                 {"sampling_period_max_us", sampling.maxUs},
                 {"sampling_max_deviation_us", sampling.maxDeviationUs}};
    if (opts->noCompare) {
      opts->outputs.write(run, nullptr);
      return;
    }
    const sim::RunResult host = sim::runHostNative(scenario);
    const sim::RunSummary other = sim::hostNativeSummary(scenario, host);
    opts->outputs.write(run, &other);
  });
}

}  // namespace cli
}  // namespace lazo
