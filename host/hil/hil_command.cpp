// `lazo hil`: the real firmware image in simavr against the simulated RC plant (the main job).
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/hil/hil_timing.hpp"
#include "host/hil/pty_bridge.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/io/atomic_file.hpp"
#include "host/io/stop_signal.hpp"
#include "host/record/firmware_image.hpp"
#include "host/sim/host_run.hpp"
#include "host/sim/run_outputs.hpp"

namespace lazo {
namespace cli {

namespace {

// Where --pty-link may go: nothing there yet, or a link (a crashed run's), never a file.
CLI::Validator ptyLinkCheck() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        struct stat st;
        if (path.empty()) return "an empty name";
        if (::lstat(path.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
          return path + " exists and is not a symlink: lazo replaces only its links";
        }
        const auto slash = path.find_last_of('/');
        const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash + 1);
        if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
          return "the folder of " + path + " does not exist";
        }
        return "";
      },
      "LINK");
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
                "record is read from the image")
      ->check(cli::inputFile(1 << 20));
  c->add_option("--vcd", opts->vcd, "Write a VCD trace (PD6, ADC triggers, UART, PD7) for GTKWave")
      ->check(cli::outputFile());
  c->add_flag("--no-compare", opts->noCompare, "Skip the host-native run of the same scenario");
  c->add_option("--silence-limit", opts->silence,
                "Simulated seconds without a UART byte that count as a hung firmware")
      ->transform(cli::number(0.01, 3600, "s"))
      ->capture_default_str();
  c->add_flag("--pty", opts->pty,
              "Expose the simulated UNO's UART as a pseudo-terminal, paced to wall time");
  c->add_option("--pace", opts->pace, "With --pty: simulated seconds per wall second")
      ->transform(cli::number(0.01, 1e4))
      ->capture_default_str();
  c->add_option("--pty-link", opts->ptyLink,
                "With --pty: also make this symlink to the pty (replaces only a symlink)")
      ->check(ptyLinkCheck());
  c->add_option("--inject-garbage", opts->garbage,
                "T:TEXT: mix TEXT (escapes \\n \\r \\t \\xNN) into the UART stream at T s, as "
                "line noise would (repeatable)");
  c->callback([opts] {
    // From the start of the work: a signal at any point ends the run with what it has.
    io::StopOnSignal stop;
    opts->outputs.validate();
    cli::requireDistinctOutputs({{"--csv", opts->outputs.csv},
                                 {"--lines", opts->outputs.lines},
                                 {"--plot", opts->outputs.noPlot ? "" : opts->outputs.plot},
                                 {"--vcd", opts->vcd},
                                 {"--pty-link", opts->ptyLink}});
    if (!opts->ptyLink.empty() && !opts->pty) {
      throw std::invalid_argument("--pty-link needs --pty");
    }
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
      if (b.t > scenario.duration) {
        throw std::invalid_argument("--inject-garbage: '" + spec +
                                    "' lies after the run's end (--duration)");
      }
      config.events.push_back({hil::Event::Kind::kInjectBytes, b.t, b.bytes});
    }
    // The harness takes events in time order.
    std::stable_sort(config.events.begin(), config.events.end(),
                     [](const hil::Event& a, const hil::Event& b) { return a.t < b.t; });
    // The trace is written by simavr into a secure temporary, renamed into place at the end.
    std::unique_ptr<io::AtomicFile> vcd;
    if (!opts->vcd.empty()) {
      vcd = std::make_unique<io::AtomicFile>(opts->vcd);
      vcd->close();
      config.vcdPath = vcd->temporaryPath();
    }
    std::unique_ptr<hil::PtyBridge> bridge;
    if (opts->pty) {
      bridge = std::make_unique<hil::PtyBridge>(opts->ptyLink);
      std::printf("pty: %s (9600 baud telemetry, %.3gx real time)\n", bridge->name().c_str(),
                  opts->pace);
      std::fflush(stdout);
      config.pace = opts->pace;
      config.onUartByte = [b = bridge.get()](char c, double) { b->write(c); };
    }
    config.stop = io::StopOnSignal::flag();
    const hil::HilResult hil = hil::runHil(config);
    if (bridge) bridge->removeLink();
    if (vcd) vcd->commit();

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
    if (hil.interrupted) {
      // What was recorded is kept, marked partial; no host-native run of the whole scenario.
      char why[160];
      std::snprintf(why, sizeof why, "interrupted by %s at t = %.3f s (simulated) of %.3f s",
                    io::StopOnSignal::name(), run.simulatedSeconds, scenario.duration);
      run.partial = why;
      opts->outputs.write(run, nullptr);
      throw std::runtime_error(std::string("hil: ") + why + ": wrote the " +
                               std::to_string(hil.telemetry.records.size()) +
                               " lines recorded, marked partial");
    }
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
