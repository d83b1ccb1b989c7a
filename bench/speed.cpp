// Simulation speed, in simulated seconds per wall second (Google Benchmark's rate counter):
// the host-native loop (control core + hal/host + exact RC plant) and the HIL run (the real .hex
// in simavr), both on the seed's 48-s square-wave scenario.
#include <benchmark/benchmark.h>

#include "host/hil/simavr_board.hpp"
#include "host/sim/host_run.hpp"

namespace {

void hostNativeSeedScenario(benchmark::State& state) {
  const lazo::sim::Scenario scenario;
  for (auto _ : state) {
    auto result = lazo::sim::runHostNative(scenario);
    benchmark::DoNotOptimize(result.finalOutput);
  }
  state.counters["simulated_s_per_wall_s"] = benchmark::Counter(
      scenario.duration * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(hostNativeSeedScenario)->Unit(benchmark::kMillisecond)->UseRealTime();

void hilSeedScenario(benchmark::State& state) {
  const lazo::sim::Scenario scenario;
  const auto config = lazo::hil::hilConfigFor(scenario);
  for (auto _ : state) {
    auto result = lazo::hil::runHil(config);
    benchmark::DoNotOptimize(result.cycles);
  }
  state.counters["simulated_s_per_wall_s"] = benchmark::Counter(
      scenario.duration * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(hilSeedScenario)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
