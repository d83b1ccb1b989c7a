#include "host/sim/host_run.hpp"

#include <algorithm>
#include <memory>

#include "hal/host/host_board.hpp"
#include "host/record/record_json.hpp"

namespace lazo {
namespace sim {

namespace {
constexpr double kQ1Volts = core::kFullScaleVolts / (2.0 * core::kAdcMaxCounts);  // Q1 of a count
}  // namespace

RunResult runHostNative(const Scenario& scenario, const lti::StateSpace* plant) {
  scenario.validate();
  hal::host::BoardConfig config;
  config.plant = plant ? scenario.disturbances.schedule(*plant) : scenario.circuitSchedule();
  config.supplyVolts = scenario.supplyVolts;
  // Any other plant starts at rest (an empty state).
  if (!plant) config.initialState = Eigen::Vector2d(scenario.v1Initial, scenario.v2Initial);
  config.potentiometer = [p = scenario.potentiometer](double t) { return p.at(t); };
  config.switchHigh = scenario.switchLevel();
  config.sensor = sensorModel(scenario);
  hal::host::Board board(config);
  if (scenario.saved) board.eeprom() = record::eepromWith(*scenario.saved);
  for (const auto& s : scenario.sends) board.send(s.t, s.bytes);
  hal::host::attach(&board);

  // The image: its descriptor's record, as the firmware's main() hands it to the application.
  const core::Settings image = scenario.image;
  auto app = std::make_unique<core::Application>();
  hal::init();
  app->begin(&image);
  const uint32_t samples = scenario.samples();
  // A telemetry line and some replies a sample: reserved at once, not grown byte by byte.
  board.reserveUartBytes(std::min<size_t>(size_t(samples) * 64, size_t(1) << 20));
  // The resets and power cycles, in time order.
  std::vector<std::pair<double, hal::ResetCause>> resets;
  for (double t : scenario.resets) resets.emplace_back(t, hal::ResetCause::kExternal);
  for (double t : scenario.powerCycles) resets.emplace_back(t, hal::ResetCause::kPowerOn);
  std::stable_sort(resets.begin(), resets.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  size_t nextReset = 0;
  uint32_t sampled = 0;
  std::vector<telemetry::Record> recorded;
  recorded.reserve(samples);
  // What the applications a reset ended had counted, added to the last one's.
  uint64_t droppedBefore = 0, missedBefore = 0;
  while (sampled < samples) {
    if (nextReset < resets.size() && board.now() >= resets[nextReset].first) {
      droppedBefore += app->counters().linesDropped;
      missedBefore += app->missedSamples();
      board.reset(resets[nextReset++].second);
      app = std::make_unique<core::Application>();  // RAM lost, retained bytes kept
      app->begin(&image);
    }
    hal::Sample sample;
    if (hal::waitForWork(sample)) {
      const double y = board.plantOutput();  // at the instant, before the new duty
      app->onSample(sample);
      const core::LoopSnapshot& at = app->snapshot();
      recorded.push_back({sampled * board::kSamplePeriodS, at.referenceQ1 * kQ1Volts, y,
                          at.pwmCounts * core::kFullScaleVolts / core::kPwmMaxCounts, -1});
      ++sampled;
    } else {
      app->onIdle();
    }
  }
  // The last line and replies still in the queue go out; the loop keeps its background work.
  for (int i = 0; i < 4; ++i) app->onIdle();
  RunResult result;
  result.simulatedSeconds = samples * board::kSamplePeriodS;
  result.telemetry = board.finishTelemetry();
  result.counters = app->counters();
  result.linesDropped = droppedBefore + app->counters().linesDropped;
  result.missedSamples = uint32_t(missedBefore + app->missedSamples());
  result.watchdogTimeouts = board.watchdogTimeouts();
  result.finalOutput = board.plantOutput();
  result.finalSettings = app->settings();
  result.eeprom = board.eeprom();
  result.samples = std::move(recorded);
  hal::host::attach(nullptr);
  return result;
}

}  // namespace sim
}  // namespace lazo
