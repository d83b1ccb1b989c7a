// Prints the firmware's figures measured in simavr against the nominal RC plant (seed scenario,
// 48 s): flash and RAM (avr-size), cycles of the control step of each controller (ADC result to
// PWM write: Application::control, entry to return), of its update phase after the PWM write
// (Application::prepareNextControl) and of the whole sample (Application::onSample), sampling
// jitter, HIL speed. Every cycle figure is the min..max over every sample of the run.
// Usage: firmware_figures [--runs N] [ELF]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/core/controller_record.hpp"
#include "host/hil/hil_timing.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/plant/rc_ladder.hpp"

namespace {

constexpr const char* kControlSymbol = "_ZN4lazo4core11Application7control";
constexpr const char* kPrepareSymbol = "_ZN4lazo4core11Application18prepareNextControl";
constexpr const char* kSampleSymbol = "_ZN4lazo4core11Application8onSample";
constexpr const char* kSuperviseSymbol = "_ZN4lazo4core10Supervisor5check";

std::string run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "";
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, pipe.get())) out += buf;
  return out;
}

lazo::hil::HilConfig seedScenario(
    const std::string& firmware,
    lazo::core::ControllerKind kind = lazo::core::ControllerKind::kPi) {
  lazo::sim::Scenario s;
  if (kind != lazo::core::ControllerKind::kPi) {
    // The image's record with the other law selected, saved in the EEPROM (`ctl` + `save`).
    lazo::core::Settings saved = lazo::core::defaultSettings();
    saved.controller.kind = kind;
    s.saved = saved;
  }
  return lazo::hil::hilConfigFor(s, firmware);
}

struct Cycles {
  uint64_t lo = 0, hi = 0;
  size_t calls = 0;
};

// Cycles from entering the function of an ELF symbol to its return, over the seed scenario.
Cycles profile(const std::string& elf, lazo::core::ControllerKind kind, const char* symbol,
               lazo::hil::HilResult* result = nullptr) {
  auto config = seedScenario(elf, kind);
  config.profileSymbol = symbol;
  auto r = lazo::hil::runHil(config);
  if (r.profileCycles.empty()) throw std::runtime_error(std::string(symbol) + " never ran");
  const auto [lo, hi] = std::minmax_element(r.profileCycles.begin(), r.profileCycles.end());
  Cycles c{*lo, *hi, r.profileCycles.size()};
  if (result) *result = std::move(r);
  return c;
}

// An image built before a function had its own symbol: say so and go on with the others.
void print(const char* what, const std::string& elf, lazo::core::ControllerKind kind,
           const char* symbol, lazo::hil::HilResult* result = nullptr);

void print(const char* what, const Cycles& c) {
  std::printf("  %-58s %5llu..%5llu cycles (%.2f..%.2f us), %zu calls\n", what,
              static_cast<unsigned long long>(c.lo), static_cast<unsigned long long>(c.hi),
              c.lo / 16.0, c.hi / 16.0, c.calls);
}

void print(const char* what, const std::string& elf, lazo::core::ControllerKind kind,
           const char* symbol, lazo::hil::HilResult* result) {
  try {
    print(what, profile(elf, kind, symbol, result));
  } catch (const std::runtime_error& e) {
    std::printf("  %-58s n/a (%s)\n", what, e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  std::vector<std::string> symbols;
  std::string elf = lazo::hil::defaultFirmwarePath(".elf");
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf(
          "usage: firmware_figures [--runs N] [--symbol PREFIX]... [ELF]\n"
          "Flash/RAM, control-step cycles, sampling jitter and HIL speed of the firmware\n"
          "in simavr on the seed's 48-s square-wave scenario.\n"
          "--symbol PREFIX: also the cycles of the function whose mangled name starts so\n"
          "(avr-nm lazo.elf lists them), under each law.\n");
      return 0;
    }
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
      if (runs < 1) {
        std::fprintf(stderr, "firmware_figures: --runs takes a positive number\n");
        return 2;
      }
    } else if (!std::strcmp(argv[i], "--symbol") && i + 1 < argc) {
      symbols.push_back(argv[++i]);
    } else if (argv[i][0] == '-') {
      std::fprintf(stderr, "firmware_figures: unknown option %s\n", argv[i]);
      return 2;
    } else {
      elf = argv[i];
    }
  }
  try {
    std::printf("firmware: %s\n", elf.c_str());
    std::printf("%s",
                run("avr-size -C --mcu=atmega328p '" + elf + "' | grep -E 'Program|Data'").c_str());

    lazo::hil::HilResult p;
    using lazo::core::ControllerKind;
    std::printf("PI (the seed's, the image's default; seed scenario, 48 s):\n");
    print("ADC result to PWM write (Application::control)", elf, ControllerKind::kPi,
          kControlSymbol, &p);
    print("update after the PWM write (Application::prepareNextControl)", elf, ControllerKind::kPi,
          kPrepareSymbol);
    print("whole sample (Application::onSample)", elf, ControllerKind::kPi, kSampleSymbol);
    std::printf("state feedback (the image's constants, saved as the running law):\n");
    lazo::hil::HilResult f;
    print("ADC result to PWM write (Application::control)", elf, ControllerKind::kStateFeedback,
          kControlSymbol, &f);
    print("update after the PWM write (Application::prepareNextControl)", elf,
          ControllerKind::kStateFeedback, kPrepareSymbol);
    print("whole sample (Application::onSample)", elf, ControllerKind::kStateFeedback,
          kSampleSymbol);
    const auto sf = lazo::hil::periodStats(f.outputSampleCycles, 100000.0);
    std::printf("  sampling instants: largest deviation from the 100 ms grid %.4f us\n",
                sf.maxDeviationUs);
    print("sensor and plant supervision after the PWM write (Supervisor::check)", elf,
          ControllerKind::kPi, kSuperviseSymbol);
    for (const std::string& symbol : symbols) {
      print(("PI: " + symbol).c_str(), elf, ControllerKind::kPi, symbol.c_str());
      print(("state feedback: " + symbol).c_str(), elf, ControllerKind::kStateFeedback,
            symbol.c_str());
    }
    const auto s = lazo::hil::periodStats(p.outputSampleCycles, 100000.0);
    std::printf(
        "sampling instants (A2 conversion starts, PI run): %zu periods %.4f..%.4f us, "
        "largest deviation from the 100 ms grid %.4f us\n",
        s.periods, s.minUs, s.maxUs, s.maxDeviationUs);

    {
      // A program opens the port of a UNO with its bootloader (reset on open): from the open to
      // the end of the first telemetry line, in simulated time.
      lazo::hil::HilConfig open = seedScenario(elf);
      open.samples = 10;
      open.bootloader = lazo::hil::defaultBootloaderPath();
      open.startWithOpen = true;
      const auto r = lazo::hil::runHil(open);
      const double tick0 = double(r.tick0Cycle) / lazo::hil::kCpuHz;
      const double line = tick0 + r.telemetry.records.front().t;
      std::printf(
          "port open to the first telemetry line, with the UNO's bootloader: %.3f s (bootloader "
          "%.3f s, then the first sample at %.3f s)\n",
          line, r.bootloaderSeconds, tick0);
    }
    std::vector<double> walls;
    for (int i = 0; i < runs; ++i) {
      const auto r = lazo::hil::runHil(seedScenario(elf));
      walls.push_back(r.wallSeconds);
      std::fprintf(stderr, "\rHIL speed run %d/%d", i + 1, runs);
    }
    std::fprintf(stderr, "\n");
    std::sort(walls.begin(), walls.end());
    const double median = walls[walls.size() / 2];
    std::printf(
        "HIL speed: 48 s simulated in %.4f s wall (median of %d; best %.4f s): %.0f "
        "simulated s per wall s\n",
        median, runs, walls.front(), 48.0 / median);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "firmware_figures: %s\n", e.what());
    return 1;
  }
  return 0;
}
