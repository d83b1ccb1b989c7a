#include "host/sim/host_run.hpp"

#include "hal/host/host_board.hpp"

namespace lazo {
namespace sim {

namespace {

template <core::AntiWindup kMode>
RunResult run(const Scenario& scenario, const core::ControllerGains& gains) {
  hal::host::BoardConfig config;
  config.plant = scenario.plant.model();
  config.initialState = Eigen::Vector2d(scenario.v1Initial, scenario.v2Initial);
  config.potentiometer = [p = scenario.potentiometer](double t) { return p.at(t); };
  config.switchHigh = [p = scenario.switchHigh](double t) { return p.at(t) > 0.5; };
  hal::host::Board board(config);
  hal::host::attach(&board);
  core::Application<kMode> app(gains);
  const uint32_t samples = scenario.samples();
  hal::init();
  for (uint32_t i = 0; i < samples; ++i) app.onSample(hal::waitForSample());
  RunResult result;
  result.simulatedSeconds = samples * hal::host::Board::kSamplePeriodUs * 1e-6;
  result.telemetry = board.finishTelemetry();
  result.counters = app.counters();
  result.missedSamples = app.missedSamples();
  result.watchdogTimeouts = board.watchdogTimeouts();
  result.finalOutput = board.plantOutput();
  hal::host::attach(nullptr);
  return result;
}

}  // namespace

RunResult runHostNative(const Scenario& scenario, const core::ControllerGains& gains) {
  scenario.validate();
  switch (scenario.antiWindup) {
    case core::AntiWindup::kClampState:
      return run<core::AntiWindup::kClampState>(scenario, gains);
    case core::AntiWindup::kConditional:
      return run<core::AntiWindup::kConditional>(scenario, gains);
    case core::AntiWindup::kNone:
      break;
  }
  return run<core::AntiWindup::kNone>(scenario, gains);
}

}  // namespace sim
}  // namespace lazo
