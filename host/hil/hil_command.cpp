// `lazo hil`: the real firmware image in simavr against the simulated RC plant (the main job).
#include <sys/stat.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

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

// What `lazo hil` is given, filled by CLI11.
struct HilOptions {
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
  CLI::Option* settlingOption = nullptr;  // given: grade
  CLI::Option* overshootOption = nullptr;
};

// The image, what it is graded on and how a foreign one is read (--firmware .. --profile).
void addImageOptions(CLI::App* c, HilOptions& o) {
  c->add_option("--firmware", o.firmware,
                "Firmware image (.hex or .elf, any ATmega328P image); default: this build's "
                "lazo.hex. A lazo image's controller record is read from it; an image without "
                "one (any sketch) is run as a foreign image: wired by --pwm-pin and --output-pin, "
                "measured from the simulation, read from what it prints and graded")
      ->check(cli::inputFile(1 << 20));
  c->add_flag("--foreign", o.foreign,
              "Run a lazo image as a foreign one: measured and graded from what it prints, "
              "without its controller record");
  c->add_flag("--grade", o.grade,
              "Grade a lazo image's edges too (foreign images always are): --settling, "
              "--overshoot, the time-optimal bound, PASS/FAIL per spec; exit 1 when one fails");
  o.settlingOption = c->add_option("--settling", o.sketch.specs.settlingS,
                                   "Grade: the 2 % settling spec, s (the lab's: 5 s)")
                         ->transform(cli::number(0.1, 3600, "s"))
                         ->capture_default_str();
  o.overshootOption = c->add_option("--overshoot", o.sketch.specs.overshootPercent,
                                    "Grade: the overshoot spec, % of the step (the lab's: 5 %)")
                          ->transform(cli::number(0, 100, "%"))
                          ->capture_default_str();
  c->add_option("--pwm-pin", o.sketch.pwmPin,
                "Foreign image: the PWM pin that drives the plant (3, 5, 6, 9, 10, 11)")
      ->check(CLI::IsMember(hil::pwmPinNumbers()))
      ->capture_default_str();
  c->add_option("--output-pin", o.sketch.outputPin,
                "Foreign image: the analog pin that reads the plant's output (A0, A2..A5)")
      ->capture_default_str();
  c->add_option("--columns", o.columns,
                "Foreign image: the names of bare numbers in its lines, in order (default r,y,u)");
  c->add_option("--names", o.names,
                "Foreign image: which printed name is lazo's r, y or u, e.g. r=Setpoint,y=Input,"
                "u=Output (the Arduino PID library's); default: r, y, u as printed");
  c->add_option("--reference", o.reference,
                "Foreign image: the reference to grade against when it prints no r: "
                "square:LOW,HIGH,HALF (V, V, s: HIGH first, e.g. the lab's square:1,3.5,6) or "
                "fixed:V (default: the r it prints)");
  cli::addRenamed(*c, "--seed-rows", "--published-rows",
                  "the lab report's published figures under the edges", true);
  c->add_flag("--published-rows", o.sketch.seedRows,
              "Foreign image: set the lab's published figures (Fig. 11 Simulink, Fig. 12 bench) "
              "under the edges of its square wave (1 V <-> 3.5 V, 6 s)");
  c->add_option("--profile", o.sketch.profileSymbol,
                "Foreign image (.elf): cycles per call of this function (a symbol's name or "
                "prefix, e.g. _Z7controlv)");
}

// The trace, the comparison, the second controller and the table (--vcd .. --tolerance); returns
// --versus and --table, which --pty excludes.
std::pair<CLI::Option*, CLI::Option*> addComparisonOptions(CLI::App* c, HilOptions& o) {
  c->add_option("--vcd", o.vcd, "Write a VCD trace (PD6, ADC triggers, UART, PD7) for GTKWave")
      ->check(cli::outputFile());
  c->add_flag("--no-compare", o.noCompare, "Skip the host-native run of the same scenario");
  c->add_option("--silence-limit", o.silence,
                "Simulated seconds without a UART byte that count as a hung firmware (longer "
                "than the lazo firmware's 0.1-s line period and a sketch's own)")
      ->transform(cli::number(0.2, 3600, "s"))
      ->capture_default_str();
  std::string contenders;
  for (const auto& n : hil::contenderNames()) contenders += (contenders.empty() ? "" : ", ") + n;
  CLI::Option* versusOption =
      c->add_option("--versus", o.versus,
                    "Also run this controller of the image (" + contenders +
                        ") on the same scenario, or a second image (B.hex, B.elf), graded as a "
                        "sketch: both edge by edge against the time-optimal bound (x the limit), "
                        "side by side, both in the plot")
          ->check(versusCheck());
  CLI::Option* tableOption = c->add_flag(
      "--table", o.table,
      "Print the table of controllers (" + contenders +
          ") against the time-optimal bound per edge, nominal plant and worst corner of "
          "--tolerance, each run in simavr (24 s per plant); writes no files");
  cli::addRenamed(*c, "--seeds", "--noise-seeds", "noise sequences per plant with --table");
  c->add_option("--noise-seeds", o.seeds,
                "With --table and --adc-noise: noise sequences per plant (from --noise-seed on); "
                "each figure the worst of them, their median beside")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  c->add_option("--tolerance", o.tolerancePercent,
                "With --table: +- percent of every part, 16 corners")
      ->transform(cli::number(0, 90, "%"))
      ->capture_default_str();
  return {versusOption, tableOption};
}

// The bench session and the faults injected into a run (--pty .. --hang-at).
void addPtyOptions(CLI::App* c, HilOptions& o, CLI::Option* versusOption,
                   CLI::Option* tableOption) {
  c->add_flag("--pty", o.pty,
              "Expose the simulated UNO's UART as a pseudo-terminal, both ways (telemetry out, "
              "commands in), paced to wall time; the run starts when the first client opens the "
              "pty (see --no-wait), so `lazo monitor|tune|step-test --port` may start before or "
              "after it; its outputs default to out/pty.csv, .txt and .png (the main job's "
              "out/hil.* stay as they are)")
      ->excludes(versusOption)
      ->excludes(tableOption);
  tableOption->excludes(versusOption);
  c->add_option("--pace", o.pace, "With --pty: simulated seconds per wall second")
      ->transform(cli::number(0.01, 1e4))
      ->capture_default_str();
  c->add_option("--pty-link", o.ptyLink,
                "With --pty: also make this symlink to the pty (a stale symlink or one to a "
                "pseudo-terminal is replaced, anything else there is refused)")
      ->check(ptyLinkCheck());
  c->add_flag("--no-wait", o.noWait,
              "With --pty: start at once instead of waiting for the first client");
  c->add_option("--wait-client", o.waitClient,
                "With --pty: give up (exit 1) when no client opened the pty within this many "
                "wall seconds (default: wait for ever)")
      ->transform(cli::number(0.001, 1e6));
  c->add_option("--inject-garbage", o.garbage,
                "T:TEXT: mix TEXT (escapes \\n \\r \\t \\xNN) into the UART stream at T s, as "
                "line noise would (repeatable)");
  c->add_option("--hang-at", o.hangs,
                "T[:timer|adc]: stop the firmware's progress at T s from outside (Timer1's or the "
                "ADC's interrupt off; default timer) until the watchdog resets it (repeatable)");
}

// The outputs a run writes: a bench session (--pty) its own files, never the job's plot; refused
// before the run when they cannot be written.
void chooseOutputs(HilOptions& o, const CLI::App& c) {
  if (o.pty) {
    const sim::RunOutputs pty{"out/pty"};
    if (c.count("--csv") == 0) o.outputs.csv = pty.csv;
    if (c.count("--lines") == 0) o.outputs.lines = pty.lines;
    if (c.count("--plot") == 0) o.outputs.plot = pty.plot;
  }
  o.outputs.validate();
  cli::requireDistinctOutputs({{"--csv", o.outputs.csv},
                               {"--lines", o.outputs.lines},
                               {"--plot", o.outputs.noPlot ? "" : o.outputs.plot},
                               {"--vcd", o.vcd},
                               {"--pty-link", o.ptyLink}});
}

// The image a run is about and what follows from it and the options.
struct HilPlan {
  std::string firmware;
  bool lazoImage = false;    // it carries a lazo descriptor
  bool versusImage = false;  // --versus names a second image
  bool asSketch = false;     // run and graded as a sketch
  bool grade = false;
  sim::Scenario scenario;
};

// The controller the image carries, from its descriptor: the host-native run beside runs it. A
// sketch's options are read here, before any run.
HilPlan planRun(HilOptions& o) {
  HilPlan p;
  p.firmware = o.firmware.empty() ? hil::defaultFirmwarePath() : o.firmware;
  const auto descriptor = record::findDescriptor(record::readFirmwareImage(p.firmware));
  p.lazoImage = descriptor.has_value();
  p.versusImage = isImagePath(o.versus);
  p.asSketch = !descriptor || o.foreign || p.versusImage;
  p.grade = o.grade || !o.settlingOption->empty() || !o.overshootOption->empty();
  p.scenario = o.scenario.resolve(descriptor ? descriptor->defaults : core::defaultSettings());
  if (!p.asSketch) return p;
  if (p.scenario.saved) {
    usage(std::string(p.lazoImage ? "--foreign" : "a foreign image (no lazo descriptor)") +
          " runs the image's own controller: no --settings, --controller, --gain or "
          "--eeprom settings to save");
  }
  if (o.table || (!o.versus.empty() && !p.versusImage)) {
    usage("--table and --versus CONTROLLER need a lazo image run as one (" +
          std::string(p.lazoImage ? "without --foreign)" : "this image has no descriptor)"));
  }
  o.sketch.reference =
      o.reference.empty() ? hil::ReferenceSpec() : hil::parseReference(o.reference);
  if (!o.columns.empty()) o.sketch.columns = telemetry::parsePlotterColumns(o.columns);
  if (!o.names.empty()) o.sketch.names = telemetry::parsePlotterNames(o.names);
  hil::outputChannel(o.sketch.outputPin);
  return p;
}

// --table: every controller of the image against the bound, computed, then printed.
void printControllerTable(const HilOptions& o, const HilPlan& p) {
  std::vector<hil::Contender> rows;
  for (const auto& n : hil::contenderNames()) {
    rows.push_back(hil::contenderNamed(n, p.scenario.settings()));
  }
  hil::TableOptions t;
  t.tolerance = o.tolerancePercent / 100;
  t.adcNoiseLsb = p.scenario.adcNoiseLsb;
  t.seeds = o.seeds;
  const auto table = hil::controllerTable(rows, p.scenario, p.firmware, t);
  if (o.outputs.json) {
    std::cout << hil::tableJson(table, p.scenario, t).dump(2) << "\n";
  } else {
    std::cout << hil::formatTable(table, p.scenario, t);
  }
}

// --inject-garbage T:TEXT as the harness's event.
hil::Event garbageEvent(const std::string& spec, double duration) {
  const sim::TimedBytes b = sim::parseTimedBytes(spec, "--inject-garbage");
  if (b.t > duration) {
    throw std::invalid_argument("--inject-garbage: '" + spec +
                                "' lies after the run's end (--duration)");
  }
  return {hil::Event::Kind::kInjectBytes, b.t, b.bytes};
}

// --hang-at T[:timer|adc] as the harness's event.
hil::Event hangEvent(const std::string& spec, double duration) {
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
  if (t > duration) {
    throw std::invalid_argument("--hang-at: '" + spec + "' lies after the run's end (" +
                                text::formatNumber(duration) + " s, --duration)");
  }
  return {hil::Event::Kind::kHang, t, what};
}

// The harness's configuration from the plan and the options (the pty's hooks apart).
hil::HilConfig runConfig(const HilOptions& o, const HilPlan& p) {
  hil::HilConfig config = hil::hilConfigFor(p.scenario, p.firmware);
  o.board.apply(config, p.scenario.saved.has_value());
  if (p.asSketch) config = hil::sketchConfig(config, o.sketch);
  if (p.grade && !p.asSketch) config.profileSerialWrite = true;
  config.vcdPath = o.vcd;
  config.silenceLimit = o.silence;
  for (const auto& spec : o.garbage)
    config.events.push_back(garbageEvent(spec, p.scenario.duration));
  for (const auto& spec : o.hangs) config.events.push_back(hangEvent(spec, p.scenario.duration));
  // The harness takes events in time order.
  std::stable_sort(config.events.begin(), config.events.end(),
                   [](const hil::Event& a, const hil::Event& b) { return a.t < b.t; });
  if (!o.pty && (o.noWait || o.waitClient > 0 || !o.ptyLink.empty())) {
    throw std::invalid_argument("hil: --pty-link, --no-wait and --wait-client need --pty");
  }
  if (o.noWait && o.waitClient > 0) {
    throw std::invalid_argument("hil: --no-wait and --wait-client exclude each other");
  }
  return config;
}

// --pty: the pseudo-terminal, announced and (unless --no-wait) opened by a first client, wired
// into config.
std::unique_ptr<hil::PtyBridge> openPty(const HilOptions& o, hil::HilConfig& config) {
  auto bridge = std::make_unique<hil::PtyBridge>(o.ptyLink);
  // With --json stdout holds the report alone: the notice goes to stderr.
  std::FILE* notice = o.outputs.json ? stderr : stdout;
  std::fprintf(notice, "pty: %s (%u baud telemetry and commands, %.3gx real time)%s\n",
               bridge->name().c_str(), unsigned(board::kUartBaud), o.pace,
               o.noWait ? "" : "; waiting for a client to open it");
  std::fflush(notice);
  if (!o.noWait && !bridge->waitForClient(o.waitClient, io::StopOnSignal::flag())) {
    if (io::StopOnSignal::received()) {
      throw std::runtime_error(std::string("hil: interrupted by ") + io::StopOnSignal::name() +
                               " while waiting for a client to open the pty " + bridge->name() +
                               " (nothing recorded)");
    }
    throw std::runtime_error("hil: no client opened the pty " + bridge->name() + " within " +
                             text::formatNumber(o.waitClient) + " s (--wait-client)");
  }
  config.pace = o.pace;
  if (!o.board.noResetOnOpen) {
    // The first client's open starts the run, with its DTR pulse; every later one resets.
    config.startWithOpen = !o.noWait;
    config.pollOpen = [b = bridge.get(), seen = bridge->opens()]() mutable {
      const uint64_t now = b->opens();
      const bool opened = now > seen;
      seen = now;
      return opened;
    };
  }
  config.onUartByte = [b = bridge.get()](char c, double) { b->write(c); };
  config.pollInput = [b = bridge.get()](char& c) { return b->read(c); };
  return bridge;
}

// The simulated run itself, with its trace (--vcd) and its bench session (--pty); the EEPROM
// saved and the trace committed after it.
hil::HilResult simulate(const HilOptions& o, hil::HilConfig& config) {
  // The trace is written by simavr into a secure temporary, renamed into place at the end;
  // simavr opens it by name: one that leads through lazo's descriptor, not the output folder.
  std::unique_ptr<io::AtomicFile> vcd;
  if (!o.vcd.empty()) {
    vcd = std::make_unique<io::AtomicFile>(o.vcd);
    config.vcdPath = vcd->descriptorPath();
  }
  std::unique_ptr<hil::PtyBridge> bridge;
  if (o.pty) bridge = openPty(o, config);
  config.stop = io::StopOnSignal::flag();
  hil::HilResult hil = hil::runHil(config);
  if (bridge) bridge->removeLink();
  o.board.save(hil.eeprom);
  if (vcd) vcd->commit();
  return hil;
}

// A lazo image's run, measured: what its report shows beside the edges.
struct LazoRun {
  /// The plant's samples when the lines map one to one onto them (the edges on those); empty:
  /// the edges on the lines.
  std::optional<std::vector<telemetry::Record>> samples;
  hil::PeriodStats sampling;
  hil::BoardEvents board;  // counted from the lines received, not from what the harness did
  std::optional<hil::GradedImage> graded;  // --grade, --settling, --overshoot
};

LazoRun measureLazoRun(const HilOptions& o, const HilPlan& p, const hil::HilConfig& config,
                       const hil::HilResult& hil) {
  LazoRun r;
  if (hil::linesMatchSamples(hil)) r.samples = hil::samplesOf(hil);
  r.sampling = hil::periodStats(hil.outputSampleCycles, board::kSamplePeriodUs);
  r.board = hil::boardEvents(hil.telemetry);
  if (p.grade) {
    control::BoundTable bounds(p.scenario.plant.model());
    r.graded = hil::gradeLazoRun(config, hil, o.sketch.specs, bounds);
  }
  return r;
}

std::string lazoRunText(const HilOptions& o, const HilPlan& p, const hil::HilConfig& config,
                        const hil::HilResult& hil, const LazoRun& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "firmware: %s\nsampling (A2 conversion starts): %zu periods, %.3f..%.3f us, "
                "largest deviation from the 100 ms grid %.3f us\n",
                config.firmware.c_str(), r.sampling.periods, r.sampling.minUs, r.sampling.maxUs,
                r.sampling.maxDeviationUs);
  std::string text = buf;
  const hil::BoardEvents& board = r.board;
  std::snprintf(
      buf, sizeof buf,
      "board: %llu fault line(s)%s, %llu reset(s) (boot lines after the first; "
      "injected: %llu resets, of which %llu port opens, %llu power cycles, %llu hangs); %s, "
      "Vcc %.2f V\n",
      static_cast<unsigned long long>(board.faults),
      board.faults ? (", first at t = " + text::formatNumber(board.firstFault) + " s").c_str() : "",
      static_cast<unsigned long long>(board.boots ? board.boots - 1 : 0),
      static_cast<unsigned long long>(hil.resets), static_cast<unsigned long long>(hil.opens),
      static_cast<unsigned long long>(hil.powerCycles), static_cast<unsigned long long>(hil.hangs),
      o.board.describe().c_str(), p.scenario.supplyVolts);
  text += buf;
  if (r.graded) text += hil::formatGrades({*r.graded}, o.sketch.specs);
  return text;
}

nlohmann::json lazoRunJson(const HilOptions& o, const HilPlan& p, const hil::HilConfig& config,
                           const hil::HilResult& hil, const LazoRun& r) {
  nlohmann::json j = {{"firmware", config.firmware},
                      {"cycles", hil.cycles},
                      {"sampling_periods", r.sampling.periods},
                      {"sampling_period_min_us", r.sampling.minUs},
                      {"sampling_period_max_us", r.sampling.maxUs},
                      {"sampling_max_deviation_us", r.sampling.maxDeviationUs},
                      {"fault_lines", r.board.faults},
                      {"first_fault", r.board.firstFault},
                      {"resets", r.board.boots ? r.board.boots - 1 : 0},
                      {"resets_injected", hil.resets},
                      {"port_opens", hil.opens},
                      {"power_cycles_injected", hil.powerCycles},
                      {"bootloader", !o.board.noBootloader},
                      {"bootloader_seconds", hil.bootloaderSeconds},
                      {"vcc", p.scenario.supplyVolts},
                      {"hangs_injected", hil.hangs}};
  if (r.graded) j["grade"] = hil::gradesJson({*r.graded}, o.sketch.specs);
  return j;
}

// The run's summary for sim::RunOutputs (it points into hil and r, which must outlive it).
sim::RunSummary lazoSummary(const HilOptions& o, const HilPlan& p, const hil::HilConfig& config,
                            const hil::HilResult& hil, const LazoRun& r) {
  sim::RunSummary run;
  run.kind = "simavr";
  run.scenario = p.scenario;
  run.telemetry = &hil.telemetry;
  run.simulatedSeconds = hil.simulatedSeconds();
  run.wallSeconds = hil.wallSeconds;
  run.fastForwarded = hil.fastForwardedShare();
  if (r.samples) run.samples = &*r.samples;
  run.extraText = lazoRunText(o, p, config, hil, r);
  run.missedSamples = r.board.linesMissing;
  run.linesDropped = r.board.sequenceGaps;
  run.droppedNotMeasured = hil.telemetry.whyGapsNotMeasured();
  run.extra = lazoRunJson(o, p, config, hil, r);
  return run;
}

// What was recorded before a signal is kept, marked partial; no host-native run of the whole
// scenario. Throws, saying so.
[[noreturn]] void writePartial(const HilOptions& o, const HilPlan& p, const hil::HilResult& hil,
                               sim::RunSummary run) {
  char why[160];
  std::snprintf(why, sizeof why, "interrupted by %s at t = %.3f s (simulated) of %.3f s",
                io::StopOnSignal::name(), run.simulatedSeconds, p.scenario.duration);
  run.partial = why;
  o.outputs.write(run, nullptr);
  throw std::runtime_error(std::string("hil: ") + why + ": wrote the " +
                           std::to_string(hil.telemetry.records.size()) +
                           " lines recorded, marked partial");
}

// --versus CONTROLLER: the second controller on the same scenario, saved in the EEPROM as the
// bench link would, and the host-native run of the first (unless --no-compare).
struct VersusRun {
  hil::Contender first, versus;
  std::vector<hil::ContenderRun> runs;                         // the first's, the second's
  std::optional<std::vector<telemetry::Record>> otherSamples;  // as LazoRun::samples
  hil::BoardEvents otherBoard;
  // The host-native run of the first controller, which the report no longer shows beside.
  bool compared = false;
  size_t hostLines = 0, simavrLines = 0;
  double worstY = 0, worstU = 0;  // V: the largest differences, line by line
};

VersusRun runVersus(const HilOptions& o, const HilPlan& p, const hil::HilResult& hil) {
  VersusRun v;
  v.versus = hil::contenderNamed(o.versus, p.scenario.settings());
  control::BoundTable bounds(p.scenario.plant.model());
  v.first = {hil::contenderName(p.scenario.settings()), p.scenario.settings()};
  v.runs.push_back({v.first, hil, hil::boundedEdges(hil::samplesOf(hil), bounds)});
  v.runs.push_back(hil::runContender(v.versus, p.scenario, p.firmware, bounds));
  if (!o.noCompare) {
    const sim::RunResult host = sim::runHostNative(p.scenario);
    const auto& a = hil.telemetry.records;
    const auto& b = host.telemetry.records;
    for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
      v.worstY = std::max(v.worstY, std::fabs(a[k].y - b[k].y));
      v.worstU = std::max(v.worstU, std::fabs(a[k].u - b[k].u));
    }
    v.compared = true;
    v.hostLines = b.size();
    v.simavrLines = a.size();
  }
  const hil::HilResult& second = v.runs[1].run;
  if (hil::linesMatchSamples(second)) v.otherSamples = hil::samplesOf(second);
  v.otherBoard = hil::boardEvents(second.telemetry);
  return v;
}

std::string versusText(const HilPlan& p, const VersusRun& v) {
  std::string text = hil::formatVersus(v.runs, sim::isSeedRun(p.scenario));
  if (v.compared) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "host-native run of %s: %zu lines (simavr %zu), largest difference y %.3f V, "
                  "u %.3f V\n",
                  v.first.name.c_str(), v.hostLines, v.simavrLines, v.worstY, v.worstU);
    text += buf;
  }
  return text;
}

// Both runs written side by side, traces and rows named by their controller.
void writeVersus(const HilOptions& o, const HilPlan& p, const VersusRun& v, sim::RunSummary run) {
  run.extraText += versusText(p, v);
  run.edgesInExtraText = true;
  run.extra["versus"] = hil::versusJson(v.runs);
  if (v.compared) {
    run.extra["host_native"] = {{"lines", v.hostLines},
                                {"largest_y_difference", v.worstY},
                                {"largest_u_difference", v.worstU}};
  }
  const hil::HilResult& second = v.runs[1].run;
  sim::RunSummary other = run;
  other.kind = "simavr " + v.versus.name;
  other.scenario.saved = v.versus.settings;
  other.telemetry = &second.telemetry;
  other.samples = v.otherSamples ? &*v.otherSamples : nullptr;
  other.missedSamples = v.otherBoard.linesMissing;
  other.linesDropped = v.otherBoard.sequenceGaps;
  other.droppedNotMeasured = second.telemetry.whyGapsNotMeasured();
  other.simulatedSeconds = second.simulatedSeconds();
  other.wallSeconds = second.wallSeconds;
  other.extra = nlohmann::json::object();
  other.extraText.clear();
  run.kind = "simavr " + v.first.name;
  sim::RunOutputs outputs = o.outputs;
  if (outputs.title.empty()) {
    // Both controllers with their constants, one a line.
    outputs.title = "lazo simavr: " + record::describe(v.first.settings.controller) + "\nvs " +
                    record::describe(v.versus.settings.controller);
  }
  outputs.write(run, &other);
}

// What `lazo hil` does with a lazo image's run: its report beside the host-native run's (or the
// second controller's); exit 1 when a graded spec is missed.
void reportLazoRun(const HilOptions& o, const HilPlan& p, const hil::HilConfig& config,
                   const hil::HilResult& hil) {
  const LazoRun r = measureLazoRun(o, p, config, hil);
  const sim::RunSummary run = lazoSummary(o, p, config, hil, r);
  if (hil.interrupted) writePartial(o, p, hil, run);
  if (!o.versus.empty()) {
    writeVersus(o, p, runVersus(o, p, hil), run);
  } else if (o.noCompare) {
    o.outputs.write(run, nullptr);
  } else {
    const sim::RunResult host = sim::runHostNative(p.scenario);
    const sim::RunSummary other = sim::hostNativeSummary(p.scenario, host);
    o.outputs.write(run, &other);
  }
  if (r.graded && !r.graded->grade.pass()) {
    throw std::runtime_error("hil: " + r.graded->name + " graded FAIL (a spec missed)");
  }
}

void runHilCommand(HilOptions& o, const CLI::App& c) {
  // From the start of the work: a signal at any point ends the run with what it has.
  io::StopOnSignal stop;
  chooseOutputs(o, c);
  const HilPlan p = planRun(o);
  if (o.table) {
    printControllerTable(o, p);
    return;
  }
  hil::HilConfig config = runConfig(o, p);
  const hil::HilResult hil = simulate(o, config);
  if (!p.asSketch) {
    reportLazoRun(o, p, config, hil);
    return;
  }
  if (hil.interrupted) {
    throw std::runtime_error(std::string("hil: interrupted by ") + io::StopOnSignal::name() +
                             " at t = " + text::formatNumber(hil.simulatedSeconds(), 4) +
                             " s (simulated): a sketch is graded on a whole run");
  }
  reportSketches(config, hil, p.versusImage ? o.versus : "", o.sketch, p.scenario, o.foreign,
                 o.outputs);
}

}  // namespace

void addHilCommand(CLI::App& app) {
  auto opts = std::make_shared<HilOptions>();
  CLI::App* c = app.add_subcommand(
      "hil",
      "Run the real firmware (.hex) in simavr against the simulated RC plant: the lab's "
      "square-wave experiment by default, compared with the host-native run and the lab's figures");
  opts->scenario.add(*c);
  opts->board.add(*c);
  opts->outputs.add(*c);
  addImageOptions(c, *opts);
  const auto [versusOption, tableOption] = addComparisonOptions(c, *opts);
  addPtyOptions(c, *opts, versusOption, tableOption);
  c->callback([opts, c] { runHilCommand(*opts, *c); });
}

}  // namespace cli
}  // namespace lazo
