// Prints the firmware's figures measured in simavr against the nominal RC plant (seed scenario,
// 48 s): flash and RAM (avr-size), cycles of one control step, sampling jitter, HIL speed.
// Usage: firmware_figures [--runs N] [ELF]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "host/hil/hil_timing.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/plant/rc_ladder.hpp"

namespace {

constexpr const char* kControlSymbol = "_ZN4lazo4core11Application7control";
constexpr const char* kPrepareSymbol = "_ZN4lazo4core11Application18prepareNextControl";
constexpr const char* kSuperviseSymbol = "_ZN4lazo4core10Supervisor5check";

std::string run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "";
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, pipe.get())) out += buf;
  return out;
}

lazo::hil::HilConfig seedScenario(const std::string& firmware) {
  return lazo::hil::hilConfigFor(lazo::sim::Scenario(), firmware);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  std::string elf = lazo::hil::defaultFirmwarePath(".elf");
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf(
          "usage: firmware_figures [--runs N] [ELF]\n"
          "Flash/RAM, control-step cycles, sampling jitter and HIL speed of the firmware\n"
          "in simavr on the seed's 48-s square-wave scenario.\n");
      return 0;
    }
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
      if (runs < 1) {
        std::fprintf(stderr, "firmware_figures: --runs takes a positive number\n");
        return 2;
      }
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

    auto profiled = seedScenario(elf);
    profiled.profileSymbol = kControlSymbol;
    const auto p = lazo::hil::runHil(profiled);
    if (p.profileCycles.empty()) throw std::runtime_error("the control step never ran");
    const auto [lo, hi] = std::minmax_element(p.profileCycles.begin(), p.profileCycles.end());
    std::printf(
        "control step (Application::control: error, PI, clamp, PWM write; entry to return): "
        "%llu..%llu cycles over %zu steps (%.2f..%.2f us at 16 MHz)\n",
        static_cast<unsigned long long>(*lo), static_cast<unsigned long long>(*hi),
        p.profileCycles.size(), *lo / 16.0, *hi / 16.0);
    auto preparing = seedScenario(elf);
    preparing.profileSymbol = kPrepareSymbol;
    const auto q = lazo::hil::runHil(preparing);
    if (q.profileCycles.empty()) throw std::runtime_error("the PI update never ran");
    const auto [qlo, qhi] = std::minmax_element(q.profileCycles.begin(), q.profileCycles.end());
    std::printf(
        "PI update after the PWM write (Application::prepareNextControl, off the ADC-to-PWM "
        "path): %llu..%llu cycles\n",
        static_cast<unsigned long long>(*qlo), static_cast<unsigned long long>(*qhi));
    auto supervising = seedScenario(elf);
    supervising.profileSymbol = kSuperviseSymbol;
    const auto w = lazo::hil::runHil(supervising);
    if (w.profileCycles.empty()) throw std::runtime_error("the supervisor never ran");
    const auto [wlo, whi] = std::minmax_element(w.profileCycles.begin(), w.profileCycles.end());
    std::printf(
        "sensor and plant supervision after the PWM write (Supervisor::check, off the "
        "ADC-to-PWM path): %llu..%llu cycles\n",
        static_cast<unsigned long long>(*wlo), static_cast<unsigned long long>(*whi));
    const auto s = lazo::hil::periodStats(p.outputSampleCycles, 100000.0);
    std::printf(
        "sampling instants (A2 conversion starts): %zu periods %.4f..%.4f us, "
        "largest deviation from the 100 ms grid %.4f us\n",
        s.periods, s.minUs, s.maxUs, s.maxDeviationUs);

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
