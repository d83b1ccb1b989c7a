// `lazo hil`: the real firmware image in simavr against the simulated RC plant (the main job).
#include <sys/stat.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/hil/board_options.hpp"
#include "host/hil/controller_table.hpp"
#include "host/hil/hil_timing.hpp"
#include "host/hil/pty_bridge.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/hil/sketch_run.hpp"
#include "host/hil/uno_pins.hpp"
#include "host/io/atomic_file.hpp"
#include "host/io/stop_signal.hpp"
#include "host/record/firmware_image.hpp"
#include "host/record/record_json.hpp"
#include "host/sim/host_run.hpp"
#include "host/sim/run_outputs.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace cli {

namespace {

// Where --pty-link may go: nothing there yet, or an earlier run's link (hil::ptyLinkProblem), in
// a folder that exists.
CLI::Validator ptyLinkCheck() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        struct stat st;
        if (path.empty()) return "an empty name";
        const std::string problem = hil::ptyLinkProblem(path);
        if (!problem.empty()) return problem;
        const auto slash = path.find_last_of('/');
        const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash + 1);
        if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
          return "the folder of " + path + " does not exist";
        }
        return "";
      },
      "LINK");
}

// --versus: a controller of the image, or a second image (.hex, .elf).
CLI::Validator versusCheck() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        for (const auto& n : hil::contenderNames()) {
          if (value == n) return "";
        }
        struct stat st;
        const bool image = value.size() > 4 && (value.compare(value.size() - 4, 4, ".hex") == 0 ||
                                                value.compare(value.size() - 4, 4, ".elf") == 0);
        if (!image) return "'" + value + "' is neither a controller nor an image (.hex, .elf)";
        if (::stat(value.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
          return "the image " + value + " does not exist";
        }
        return "";
      },
      "CONTROLLER|IMAGE");
}

bool isImagePath(const std::string& s) {
  return s.size() > 4 &&
         (s.compare(s.size() - 4, 4, ".hex") == 0 || s.compare(s.size() - 4, 4, ".elf") == 0);
}

// A usage error from the callback: exit 2, as CLI11's own.
[[noreturn]] void usage(const std::string& message) {
  throw CLI::ArgumentMismatch("hil: " + message);
}

// The sketch's summary for sim::RunOutputs: its samples as the lines file, CSV and plot show them.
sim::RunSummary sketchSummary(const hil::SketchRun& s, const sim::Scenario& scenario) {
  sim::RunSummary run;
  run.kind = "simavr";
  run.scenario = scenario;
  run.telemetry = &s.shown;
  run.simulatedSeconds = s.run.simulatedSeconds();
  run.wallSeconds = s.run.wallSeconds;
  run.fastForwarded = s.run.fastForwardedShare();
  run.controller = s.graded.foreign ? "unknown: a foreign image (no lazo descriptor), "
                                      "measured from the simulation and from what it prints"
                                    : "the image's, measured as a sketch's (--foreign)";
  run.droppedNotMeasured = "a sketch's lines carry no sample numbers";
  const size_t lines = s.lines.records.size(), samples = s.samples.size();
  run.missedSamples = samples > lines ? samples - lines : 0;
  run.edgesInExtraText = true;
  return run;
}

// What `lazo hil` does with an image run as a sketch (a foreign one, --foreign, --versus IMAGE):
// one or two images measured and graded, side by side; exit 1 when a spec is missed.
void reportSketches(hil::HilConfig config, hil::HilResult first, const std::string& versusImage,
                    const hil::SketchOptions& options, const sim::Scenario& scenario,
                    bool forceForeign, sim::RunOutputs outputs) {
  control::BoundTable bounds(scenario.plant.model());
  const auto foreignImage = [&](const std::string& path) {
    return forceForeign || !record::findDescriptor(record::readFirmwareImage(path));
  };
  std::vector<hil::SketchRun> runs;
  const bool foreign = foreignImage(config.firmware);
  runs.push_back(hil::gradeSketch(config, std::move(first), options, foreign, bounds));
  if (!versusImage.empty()) {
    config.pollOpen = nullptr;  // the second image runs alone, without the pty
    config.onUartByte = nullptr;
    config.pollInput = nullptr;
    config.pace = 0;
    config.startWithOpen = false;
    config.firmware = versusImage;
    config.vcdPath.clear();
    runs.push_back(hil::runSketch(config, options, foreignImage(versusImage), bounds));
  }
  std::vector<hil::GradedImage> graded;
  for (const auto& r : runs) graded.push_back(r.graded);
  sim::RunSummary run = sketchSummary(runs[0], scenario);
  run.extraText = "reference: " + options.reference.describe() + "\n" +
                  hil::formatGrades(graded, options.specs, options.seedRows);
  run.extra = {{"foreign", runs[0].graded.foreign},
               {"reference", options.reference.describe()},
               {"grade", hil::gradesJson(graded, options.specs)}};
  if (outputs.title.empty()) {
    outputs.title = "lazo simavr: " + runs[0].graded.name +
                    (runs.size() > 1 ? " vs " + runs[1].graded.name : "");
  }
  if (runs.size() > 1) {
    sim::RunSummary other = sketchSummary(runs[1], scenario);
    run.kind = "simavr " + runs[0].graded.name;
    other.kind = "simavr " + runs[1].graded.name;
    outputs.write(run, &other);
  } else {
    outputs.write(run, nullptr);
  }
  for (const auto& g : graded) {
    if (!g.grade.pass())
      throw std::runtime_error("hil: " + g.name + " graded FAIL (a spec missed)");
  }
}

}  // namespace

void addHilCommand(CLI::App& app) {
  struct Options {
    sim::ScenarioOptions scenario;
    hil::BoardOptions board;
    sim::RunOutputs outputs{"out/hil"};
    std::string firmware, vcd;
    bool noCompare = false, pty = false, noWait = false;
    double waitClient = 0;
    double pace = 1.0, silence = 1.0;
    std::string ptyLink;
    std::vector<std::string> garbage, hangs;
    std::string versus;
    bool table = false;
    bool foreign = false, grade = false;
    hil::SketchOptions sketch;
    std::string columns, names, reference;
    double tolerancePercent = 20;
    int seeds = 1;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "hil",
      "Run the real firmware (.hex) in simavr against the simulated RC plant: the lab's "
      "square-wave experiment by default, compared with the host-native run and the lab's figures");
  opts->scenario.add(*c);
  opts->board.add(*c);
  opts->outputs.add(*c);
  c->add_option("--firmware", opts->firmware,
                "Firmware image (.hex or .elf, any ATmega328P image); default: this build's "
                "lazo.hex. A lazo image's controller record is read from it; an image without "
                "one (any sketch) is run as a foreign image: wired by --pwm-pin and --output-pin, "
                "measured from the simulation, read from what it prints and graded")
      ->check(cli::inputFile(1 << 20));
  c->add_flag("--foreign", opts->foreign,
              "Run a lazo image as a foreign one: measured and graded from what it prints, "
              "without its controller record");
  c->add_flag("--grade", opts->grade,
              "Grade a lazo image's edges too (foreign images always are): --settling, "
              "--overshoot, the time-optimal bound, PASS/FAIL per spec; exit 1 when one fails");
  CLI::Option* settlingOption = c->add_option("--settling", opts->sketch.specs.settlingS,
                                              "Grade: the 2 % settling spec, s (the lab's: 5 s)")
                                    ->transform(cli::number(0.1, 3600, "s"))
                                    ->capture_default_str();
  CLI::Option* overshootOption =
      c->add_option("--overshoot", opts->sketch.specs.overshootPercent,
                    "Grade: the overshoot spec, % of the step (the lab's: 5 %)")
          ->transform(cli::number(0, 100, "%"))
          ->capture_default_str();
  c->add_option("--pwm-pin", opts->sketch.pwmPin,
                "Foreign image: the PWM pin that drives the plant (3, 5, 6, 9, 10, 11)")
      ->check(CLI::IsMember(hil::pwmPinNumbers()))
      ->capture_default_str();
  c->add_option("--output-pin", opts->sketch.outputPin,
                "Foreign image: the analog pin that reads the plant's output (A0, A2..A5)")
      ->capture_default_str();
  c->add_option("--columns", opts->columns,
                "Foreign image: the names of bare numbers in its lines, in order (default r,y,u)");
  c->add_option("--names", opts->names,
                "Foreign image: which printed name is lazo's r, y or u, e.g. r=Setpoint,y=Input,"
                "u=Output (the Arduino PID library's); default: r, y, u as printed");
  c->add_option("--reference", opts->reference,
                "Foreign image: the reference to grade against when it prints no r: "
                "square:LOW,HIGH,HALF (V, V, s: HIGH first, e.g. the lab's square:1,3.5,6) or "
                "fixed:V (default: the r it prints)");
  cli::addRenamed(*c, "--seed-rows", "--published-rows",
                  "the lab report's published figures under the edges", true);
  c->add_flag("--published-rows", opts->sketch.seedRows,
              "Foreign image: set the lab's published figures (Fig. 11 Simulink, Fig. 12 bench) "
              "under the edges of its square wave (1 V <-> 3.5 V, 6 s)");
  c->add_option("--profile", opts->sketch.profileSymbol,
                "Foreign image (.elf): cycles per call of this function (a symbol's name or "
                "prefix, e.g. _Z7controlv)");
  c->add_option("--vcd", opts->vcd, "Write a VCD trace (PD6, ADC triggers, UART, PD7) for GTKWave")
      ->check(cli::outputFile());
  c->add_flag("--no-compare", opts->noCompare, "Skip the host-native run of the same scenario");
  c->add_option("--silence-limit", opts->silence,
                "Simulated seconds without a UART byte that count as a hung firmware (longer "
                "than the lazo firmware's 0.1-s line period and a sketch's own)")
      ->transform(cli::number(0.2, 3600, "s"))
      ->capture_default_str();
  std::string contenders;
  for (const auto& n : hil::contenderNames()) contenders += (contenders.empty() ? "" : ", ") + n;
  CLI::Option* versusOption =
      c->add_option("--versus", opts->versus,
                    "Also run this controller of the image (" + contenders +
                        ") on the same scenario, or a second image (B.hex, B.elf), graded as a "
                        "sketch: both edge by edge against the time-optimal bound (x the limit), "
                        "side by side, both in the plot")
          ->check(versusCheck());
  CLI::Option* tableOption = c->add_flag(
      "--table", opts->table,
      "Print the table of controllers (" + contenders +
          ") against the time-optimal bound per edge, nominal plant and worst corner of "
          "--tolerance, each run in simavr (24 s per plant); writes no files");
  cli::addRenamed(*c, "--seeds", "--noise-seeds", "noise sequences per plant with --table");
  c->add_option("--noise-seeds", opts->seeds,
                "With --table and --adc-noise: noise sequences per plant (from --noise-seed on); "
                "each figure the worst of them, their median beside")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  c->add_option("--tolerance", opts->tolerancePercent,
                "With --table: +- percent of every part, 16 corners")
      ->transform(cli::number(0, 90, "%"))
      ->capture_default_str();
  c->add_flag("--pty", opts->pty,
              "Expose the simulated UNO's UART as a pseudo-terminal, both ways (telemetry out, "
              "commands in), paced to wall time; the run starts when the first client opens the "
              "pty (see --no-wait), so `lazo monitor|tune|step-test --port` may start before or "
              "after it; its outputs default to out/pty.csv, .txt and .png (the main job's "
              "out/hil.* stay as they are)")
      ->excludes(versusOption)
      ->excludes(tableOption);
  tableOption->excludes(versusOption);
  c->add_option("--pace", opts->pace, "With --pty: simulated seconds per wall second")
      ->transform(cli::number(0.01, 1e4))
      ->capture_default_str();
  c->add_option("--pty-link", opts->ptyLink,
                "With --pty: also make this symlink to the pty (a stale symlink or one to a "
                "pseudo-terminal is replaced, anything else there is refused)")
      ->check(ptyLinkCheck());
  c->add_flag("--no-wait", opts->noWait,
              "With --pty: start at once instead of waiting for the first client");
  c->add_option("--wait-client", opts->waitClient,
                "With --pty: give up (exit 1) when no client opened the pty within this many "
                "wall seconds (default: wait for ever)")
      ->transform(cli::number(0.001, 1e6));
  c->add_option("--inject-garbage", opts->garbage,
                "T:TEXT: mix TEXT (escapes \\n \\r \\t \\xNN) into the UART stream at T s, as "
                "line noise would (repeatable)");
  c->add_option("--hang-at", opts->hangs,
                "T[:timer|adc]: stop the firmware's progress at T s from outside (Timer1's or the "
                "ADC's interrupt off; default timer) until the watchdog resets it (repeatable)");
  c->callback([opts, c, settlingOption, overshootOption] {
    // From the start of the work: a signal at any point ends the run with what it has.
    io::StopOnSignal stop;
    if (opts->pty) {
      // A bench session beside the main job writes its own files, never the job's plot.
      const sim::RunOutputs pty{"out/pty"};
      if (c->count("--csv") == 0) opts->outputs.csv = pty.csv;
      if (c->count("--lines") == 0) opts->outputs.lines = pty.lines;
      if (c->count("--plot") == 0) opts->outputs.plot = pty.plot;
    }
    opts->outputs.validate();
    cli::requireDistinctOutputs({{"--csv", opts->outputs.csv},
                                 {"--lines", opts->outputs.lines},
                                 {"--plot", opts->outputs.noPlot ? "" : opts->outputs.plot},
                                 {"--vcd", opts->vcd},
                                 {"--pty-link", opts->ptyLink}});
    // The controller the image carries, from its descriptor: the host-native run beside runs it.
    const std::string firmware =
        opts->firmware.empty() ? hil::defaultFirmwarePath() : opts->firmware;
    const auto descriptor = record::findDescriptor(record::readFirmwareImage(firmware));
    const bool versusImage = isImagePath(opts->versus);
    const bool asSketch = !descriptor || opts->foreign || versusImage;
    const bool grade = opts->grade || !settlingOption->empty() || !overshootOption->empty();
    const sim::Scenario scenario =
        opts->scenario.resolve(descriptor ? descriptor->defaults : core::defaultSettings());
    if (asSketch) {
      if (scenario.saved) {
        usage(std::string(descriptor ? "--foreign" : "a foreign image (no lazo descriptor)") +
              " runs the image's own controller: no --settings, --controller, --gain or "
              "--eeprom settings to save");
      }
      if (opts->table || (!opts->versus.empty() && !versusImage)) {
        usage("--table and --versus CONTROLLER need a lazo image run as one (" +
              std::string(descriptor ? "without --foreign)" : "this image has no descriptor)"));
      }
      opts->sketch.reference =
          opts->reference.empty() ? hil::ReferenceSpec() : hil::parseReference(opts->reference);
      if (!opts->columns.empty())
        opts->sketch.columns = telemetry::parsePlotterColumns(opts->columns);
      if (!opts->names.empty()) opts->sketch.names = telemetry::parsePlotterNames(opts->names);
      hil::outputChannel(opts->sketch.outputPin);
    }
    if (opts->table) {
      std::vector<hil::Contender> rows;
      for (const auto& n : hil::contenderNames()) {
        rows.push_back(hil::contenderNamed(n, scenario.settings()));
      }
      hil::TableOptions o;
      o.tolerance = opts->tolerancePercent / 100;
      o.adcNoiseLsb = scenario.adcNoiseLsb;
      o.seeds = opts->seeds;
      const auto table = hil::controllerTable(rows, scenario, firmware, o);
      if (opts->outputs.json) {
        std::cout << hil::tableJson(table, scenario, o).dump(2) << "\n";
      } else {
        std::cout << hil::formatTable(table, scenario, o);
      }
      return;
    }
    hil::HilConfig config = hil::hilConfigFor(scenario, firmware);
    opts->board.apply(config, scenario.saved.has_value());
    if (asSketch) config = hil::sketchConfig(config, opts->sketch);
    if (grade && !asSketch) config.profileSerialWrite = true;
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
      if (t > scenario.duration) {
        throw std::invalid_argument("--hang-at: '" + spec + "' lies after the run's end (" +
                                    text::formatNumber(scenario.duration) + " s, --duration)");
      }
      config.events.push_back({hil::Event::Kind::kHang, t, what});
    }
    // The harness takes events in time order.
    std::stable_sort(config.events.begin(), config.events.end(),
                     [](const hil::Event& a, const hil::Event& b) { return a.t < b.t; });
    if (!opts->pty && (opts->noWait || opts->waitClient > 0 || !opts->ptyLink.empty())) {
      throw std::invalid_argument("hil: --pty-link, --no-wait and --wait-client need --pty");
    }
    if (opts->noWait && opts->waitClient > 0) {
      throw std::invalid_argument("hil: --no-wait and --wait-client exclude each other");
    }
    // The trace is written by simavr into a secure temporary, renamed into place at the end;
    // simavr opens it by name: one that leads through lazo's descriptor, not the output folder.
    std::unique_ptr<io::AtomicFile> vcd;
    if (!opts->vcd.empty()) {
      vcd = std::make_unique<io::AtomicFile>(opts->vcd);
      config.vcdPath = vcd->descriptorPath();
    }
    std::unique_ptr<hil::PtyBridge> bridge;
    if (opts->pty) {
      bridge = std::make_unique<hil::PtyBridge>(opts->ptyLink);
      // With --json stdout holds the report alone: the notice goes to stderr.
      std::FILE* notice = opts->outputs.json ? stderr : stdout;
      std::fprintf(notice, "pty: %s (%u baud telemetry and commands, %.3gx real time)%s\n",
                   bridge->name().c_str(), unsigned(board::kUartBaud), opts->pace,
                   opts->noWait ? "" : "; waiting for a client to open it");
      std::fflush(notice);
      if (!opts->noWait && !bridge->waitForClient(opts->waitClient, io::StopOnSignal::flag())) {
        if (io::StopOnSignal::received()) {
          throw std::runtime_error(std::string("hil: interrupted by ") + io::StopOnSignal::name() +
                                   " while waiting for a client to open the pty " + bridge->name() +
                                   " (nothing recorded)");
        }
        throw std::runtime_error("hil: no client opened the pty " + bridge->name() + " within " +
                                 text::formatNumber(opts->waitClient) + " s (--wait-client)");
      }
      config.pace = opts->pace;
      if (!opts->board.noResetOnOpen) {
        // The first client's open starts the run, with its DTR pulse; every later one resets.
        config.startWithOpen = !opts->noWait;
        config.pollOpen = [b = bridge.get(), seen = bridge->opens()]() mutable {
          const uint64_t now = b->opens();
          const bool opened = now > seen;
          seen = now;
          return opened;
        };
      }
      config.onUartByte = [b = bridge.get()](char c, double) { b->write(c); };
      config.pollInput = [b = bridge.get()](char& c) { return b->read(c); };
    }
    config.stop = io::StopOnSignal::flag();
    const hil::HilResult hil = hil::runHil(config);
    if (bridge) bridge->removeLink();
    opts->board.save(hil.eeprom);
    if (vcd) vcd->commit();
    if (asSketch) {
      if (hil.interrupted) {
        throw std::runtime_error(std::string("hil: interrupted by ") + io::StopOnSignal::name() +
                                 " at t = " + text::formatNumber(hil.simulatedSeconds(), 4) +
                                 " s (simulated): a sketch is graded on a whole run");
      }
      reportSketches(config, hil, versusImage ? opts->versus : "", opts->sketch, scenario,
                     opts->foreign, opts->outputs);
      return;
    }

    sim::RunSummary run;
    run.kind = "simavr";
    run.scenario = scenario;
    run.telemetry = &hil.telemetry;
    run.simulatedSeconds = hil.simulatedSeconds();
    run.wallSeconds = hil.wallSeconds;
    run.fastForwarded = hil.fastForwardedShare();
    // The edges on the plant's samples when the lines map one to one onto them.
    std::vector<telemetry::Record> samples;
    if (hil::linesMatchSamples(hil)) {
      samples = hil::samplesOf(hil);
      run.samples = &samples;
    }
    const auto sampling = hil::periodStats(hil.outputSampleCycles, board::kSamplePeriodUs);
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
    run.droppedNotMeasured = hil.telemetry.whyGapsNotMeasured();
    std::snprintf(
        buf, sizeof buf,
        "board: %llu fault line(s)%s, %llu reset(s) (boot lines after the first; "
        "injected: %llu resets, of which %llu port opens, %llu power cycles, %llu hangs); %s, "
        "Vcc %.2f V\n",
        static_cast<unsigned long long>(board.faults),
        board.faults ? (", first at t = " + text::formatNumber(board.firstFault) + " s").c_str()
                     : "",
        static_cast<unsigned long long>(board.boots ? board.boots - 1 : 0),
        static_cast<unsigned long long>(hil.resets), static_cast<unsigned long long>(hil.opens),
        static_cast<unsigned long long>(hil.powerCycles),
        static_cast<unsigned long long>(hil.hangs), opts->board.describe().c_str(),
        scenario.supplyVolts);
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
                 {"port_opens", hil.opens},
                 {"power_cycles_injected", hil.powerCycles},
                 {"bootloader", !opts->board.noBootloader},
                 {"bootloader_seconds", hil.bootloaderSeconds},
                 {"vcc", scenario.supplyVolts},
                 {"hangs_injected", hil.hangs}};
    // A lazo image graded on request (--grade, --settling, --overshoot): its run as measured above.
    std::optional<hil::GradedImage> graded;
    if (grade) {
      control::BoundTable bounds(scenario.plant.model());
      graded = hil::gradeLazoRun(config, hil, opts->sketch.specs, bounds);
      run.extraText += hil::formatGrades({*graded}, opts->sketch.specs);
      run.extra["grade"] = hil::gradesJson({*graded}, opts->sketch.specs);
    }
    const auto failIfGradedFail = [&graded] {
      if (graded && !graded->grade.pass()) {
        throw std::runtime_error("hil: " + graded->name + " graded FAIL (a spec missed)");
      }
    };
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
    if (!opts->versus.empty()) {
      // The second controller on the same scenario, saved in the EEPROM as the bench link would.
      const hil::Contender versus = hil::contenderNamed(opts->versus, scenario.settings());
      control::BoundTable bounds(scenario.plant.model());
      const hil::Contender first{hil::contenderName(scenario.settings()), scenario.settings()};
      std::vector<hil::ContenderRun> runs;
      runs.push_back({first, hil, hil::boundedEdges(hil::samplesOf(hil), bounds)});
      runs.push_back(hil::runContender(versus, scenario, firmware, bounds));
      run.extraText += hil::formatVersus(runs, sim::isSeedRun(scenario));
      run.edgesInExtraText = true;
      run.extra["versus"] = hil::versusJson(runs);
      if (!opts->noCompare) {
        // The host-native run of the first controller, which the report no longer shows beside.
        const sim::RunResult host = sim::runHostNative(scenario);
        const auto& a = hil.telemetry.records;
        const auto& b = host.telemetry.records;
        double worstY = 0, worstU = 0;
        for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
          worstY = std::max(worstY, std::fabs(a[k].y - b[k].y));
          worstU = std::max(worstU, std::fabs(a[k].u - b[k].u));
        }
        std::snprintf(buf, sizeof buf,
                      "host-native run of %s: %zu lines (simavr %zu), largest difference y %.3f V, "
                      "u %.3f V\n",
                      first.name.c_str(), b.size(), a.size(), worstY, worstU);
        run.extraText += buf;
        run.extra["host_native"] = {{"lines", b.size()},
                                    {"largest_y_difference", worstY},
                                    {"largest_u_difference", worstU}};
      }
      sim::RunSummary other = run;
      other.kind = "simavr " + versus.name;
      other.scenario.saved = versus.settings;
      other.telemetry = &runs[1].run.telemetry;
      std::vector<telemetry::Record> otherSamples;
      other.samples = nullptr;
      if (hil::linesMatchSamples(runs[1].run)) {
        otherSamples = hil::samplesOf(runs[1].run);
        other.samples = &otherSamples;
      }
      const hil::BoardEvents otherBoard = hil::boardEvents(runs[1].run.telemetry);
      other.missedSamples = otherBoard.linesMissing;
      other.linesDropped = otherBoard.sequenceGaps;
      other.droppedNotMeasured = runs[1].run.telemetry.whyGapsNotMeasured();
      other.simulatedSeconds = runs[1].run.simulatedSeconds();
      other.wallSeconds = runs[1].run.wallSeconds;
      other.extra = nlohmann::json::object();
      other.extraText.clear();
      run.kind = "simavr " + first.name;  // both traces and rows named by their controller
      sim::RunOutputs outputs = opts->outputs;
      if (outputs.title.empty()) {
        // Both controllers with their constants, one a line.
        outputs.title = "lazo simavr: " + record::describe(first.settings.controller) + "\nvs " +
                        record::describe(versus.settings.controller);
      }
      outputs.write(run, &other);
      failIfGradedFail();
      return;
    }
    if (opts->noCompare) {
      opts->outputs.write(run, nullptr);
      failIfGradedFail();
      return;
    }
    const sim::RunResult host = sim::runHostNative(scenario);
    const sim::RunSummary other = sim::hostNativeSummary(scenario, host);
    opts->outputs.write(run, &other);
    failIfGradedFail();
  });
}

}  // namespace cli
}  // namespace lazo
