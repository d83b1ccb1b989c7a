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
#include "host/record/firmware_image.hpp"
#include "host/sim/host_run.hpp"
#include "host/sim/run_outputs.hpp"

namespace lazo {
namespace cli {

void addHilCommand(CLI::App& app) {
  struct Options {
    sim::ScenarioOptions scenario;
    sim::RunOutputs outputs{"out/hil"};
    std::string firmware, vcd;
    bool noCompare = false, pty = false;
    double pace = 1.0, silence = 1.0;
    std::string ptyLink;
    std::vector<std::string> garbage, hangs;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "hil",
      "Run the real firmware (.hex) in simavr against the simulated RC plant: the seed's "
      "square-wave experiment by default, compared with the host-native run and the seed");
  opts->scenario.add(*c);
  opts->outputs.add(*c);
  c->add_option("--firmware", opts->firmware,
                "Firmware image (.hex or .elf); default: this build's lazo.hex. Its controller "
                "record is read from the image");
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
  c->add_option("--hang-at", opts->hangs,
                "T[:timer|adc]: stop the firmware's progress at T s from outside (Timer1's or the "
                "ADC's interrupt off; default timer) until the watchdog resets it (repeatable)");
  c->callback([opts] {
    // The controller the image carries, from its descriptor: the host-native run beside runs it.
    const std::string firmware =
        opts->firmware.empty() ? hil::defaultFirmwarePath() : opts->firmware;
    const core::ImageDescriptor descriptor =
        record::requireDescriptor(record::readFirmwareImage(firmware));
    const sim::Scenario scenario = opts->scenario.resolve(descriptor.defaults);
    hil::HilConfig config = hil::hilConfigFor(scenario, firmware);
    config.vcdPath = opts->vcd;
    config.silenceLimit = opts->silence;
    for (const auto& spec : opts->garbage) {
      const sim::TimedBytes b = sim::parseTimedBytes(spec, "--inject-garbage");
      config.events.push_back({hil::Event::Kind::kInjectBytes, b.t, b.bytes});
    }
    for (const auto& spec : opts->hangs) {
      const auto colon = spec.find(':');
      const std::string what = colon == std::string::npos ? "timer" : spec.substr(colon + 1);
      size_t used = 0;
      double t = -1;
      try {
        t = std::stod(spec.substr(0, colon), &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != std::min(colon, spec.size()) || !(t >= 0 && t <= 1e6) ||
          (what != "timer" && what != "adc")) {
        throw std::invalid_argument("--hang-at: '" + spec +
                                    "' is not T[:timer|adc] with T in 0..1e6 s");
      }
      config.events.push_back({hil::Event::Kind::kHang, t, what});
    }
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
    // Counted from the lines received, not from what the harness did.
    const hil::BoardEvents board = hil::boardEvents(hil.telemetry);
    run.missedSamples = board.linesMissing;
    run.linesDropped = board.sequenceGaps;
    std::snprintf(
        buf, sizeof buf,
        "board: %llu fault line(s)%s, %llu reset(s) (boot lines after the first; "
        "injected: %llu resets, %llu hangs)\n",
        static_cast<unsigned long long>(board.faults),
        board.faults ? (", first at t = " + std::to_string(board.firstFault) + " s").c_str() : "",
        static_cast<unsigned long long>(board.boots ? board.boots - 1 : 0),
        static_cast<unsigned long long>(hil.resets), static_cast<unsigned long long>(hil.hangs));
    run.extraText += buf;
    run.extra = {{"firmware", config.firmware},
                 {"cycles", hil.cycles},
                 {"sampling_periods", sampling.periods},
                 {"sampling_period_min_us", sampling.minUs},
                 {"sampling_period_max_us", sampling.maxUs},
                 {"sampling_max_deviation_us", sampling.maxDeviationUs},
                 {"fault_lines", board.faults},
                 {"first_fault", board.firstFault},
                 {"resets", board.boots ? board.boots - 1 : 0},
                 {"resets_injected", hil.resets},
                 {"hangs_injected", hil.hangs}};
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
