// The host-native closed loop (control core + hal/host + exact RC plant) against the seed's
// numbers (reference-numbers.md, 001 Fig. 11) and against an independent float model of the
// difference equation driving the same simulated board.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hal/host/host_board.hpp"
#include "hal/host/uno_converters.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/host_run.hpp"
#include "tests/support/host_app.hpp"
#include "tests/support/seed_pi_model.hpp"

namespace {

using namespace lazo;

struct EdgeSummary {
  std::vector<sim::Edge> rising, falling;  // 1 -> 3.5 V and 3.5 -> 1 V, without the start
};

EdgeSummary edgesOf(const sim::RunResult& run) {
  EdgeSummary s;
  for (const auto& e : sim::findEdges(run.telemetry.records)) {
    if (e.isStart) continue;
    (e.to > e.from ? s.rising : s.falling).push_back(e);
  }
  return s;
}

sim::RunResult seedRun(core::AntiWindup mode) {
  sim::Scenario s;  // 48 s, switch LOW, the seed's components
  s.image.controller.antiWindup = mode;
  return sim::runHostNative(s);
}

TEST(ClosedLoop, SeedScenarioReproducesFig11) {
  const auto run = seedRun(core::AntiWindup::kNone);
  ASSERT_EQ(run.telemetry.records.size(), 480u);
  EXPECT_EQ(run.telemetry.rejected.size(), 0u);
  EXPECT_EQ(run.counters.linesDropped, 0u);
  EXPECT_EQ(run.missedSamples, 0u);
  EXPECT_EQ(run.watchdogTimeouts, 0u);
  const auto edges = edgesOf(run);
  ASSERT_EQ(edges.rising.size(), 3u);
  ASSERT_EQ(edges.falling.size(), 4u);
  for (const auto& e : edges.rising) {
    // Seed: final 3.4992 V (checked 3.4987), 2 % settling ~4.1 s (checked 4.09 s). Tolerances:
    // two ADC counts plus the telemetry's 10 mV print step; two samples of settling.
    EXPECT_NEAR(e.metrics.finalValue, 3.4992, 0.02) << e.t;
    ASSERT_TRUE(e.metrics.settlingTime) << e.t;
    EXPECT_NEAR(*e.metrics.settlingTime, 4.1, 0.2) << e.t;
  }
  for (const auto& e : edges.falling) {
    // Seed: dips 6.18 % of the 1 V target below it (checked 6.13 %), final 0.9619 V (checked
    // 0.9405 V), never within 2 % in 6 s. lazo's overshoot is in % of the step (2.5 V): the seed's
    // % of the target times 1 V / 2.5 V, 6.13 % -> 2.452 %. Tolerance: the 10 mV print step,
    // 1 % of 1 V = 0.4 % of 2.5 V. The first low edge follows the rise from 0 V, whose
    // integrator history differs: it dips less (5 % of 1 V = 2 % of the step); the periodic
    // ones are the seed's.
    ASSERT_DOUBLE_EQ(std::fabs(e.to - e.from), 2.5);
    const double dipOfTarget = e.t < 12 ? 5.0 : 6.13, toStep = 1.0 / 2.5;
    EXPECT_NEAR(e.metrics.overshootPercent, dipOfTarget * toStep, 1.0 * toStep) << e.t;
    // The same dip in volts below 1 V, from the samples directly.
    double lowest = e.to;
    for (size_t i = e.first; i <= e.last; ++i) {
      lowest = std::min(lowest, run.telemetry.records[i].y);
    }
    EXPECT_NEAR(e.metrics.overshoot, e.to - lowest, 1e-12) << e.t;
    EXPECT_NEAR(e.metrics.finalValue, 0.9405, 0.015) << e.t;
    EXPECT_FALSE(e.metrics.settlingTime) << e.t;
  }
}

TEST(ClosedLoop, AntiWindupRemovesTheDipButSettlesNoLowEdgeWithinSixSeconds) {
  const auto windup = edgesOf(seedRun(core::AntiWindup::kNone));
  for (auto mode : {core::AntiWindup::kClampState, core::AntiWindup::kConditional}) {
    const auto edges = edgesOf(seedRun(mode));
    ASSERT_EQ(edges.falling.size(), 4u);
    for (size_t k = 0; k < edges.falling.size(); ++k) {
      const auto& m = edges.falling[k].metrics;
      // Measured (README): no undershoot below 1 V (at most 0.5 % of 1 V = 0.2 % of the 2.5 V
      // step); still above the band after 6 s.
      EXPECT_LT(m.overshootPercent, windup.falling[k].metrics.overshootPercent);
      EXPECT_LE(m.overshootPercent, 0.2);
      EXPECT_GT(m.finalValue, 1.02);
      EXPECT_FALSE(m.settlingTime);
    }
    for (const auto& e : edges.rising) {
      ASSERT_TRUE(e.metrics.settlingTime);
      // Slower than with windup (no wound-up integrator to help the rise), within 6 s.
      EXPECT_GT(*e.metrics.settlingTime, 4.1);
      EXPECT_LT(*e.metrics.settlingTime, 6.0);
    }
  }
}

// The core on its simulated board against the double reference model of Listing 1
// (tests/support/seed_pi_model.hpp) on an identical board: the seed's square wave, 48 s. The
// reference model sees the ADC reading as volts (n 5 / 1023) and writes (int)(u 255 / 5).
void expectCoreWithinOnePwmCountOfFloat(core::AntiWindup mode) {
  core::Settings image = core::defaultSettings();
  image.controller.antiWindup = mode;
  test::HostApp host({}, image);
  hal::host::Board floatBoard({});
  test::SeedPiModel reference(mode);
  int worst = 0;
  for (uint32_t k = 0; k < 480; ++k) {
    host.step();
    const int coreCounts = host.app->snapshot().pwmCounts;
    hal::host::attach(nullptr);
    hal::Sample s;
    while (!floatBoard.waitForWork(s)) {
    }
    const double r = (k / 60) % 2 == 0 ? 3.5 : 1.0;
    const int floatCounts = int(reference.step(r - s.outputCounts * 5.0 / 1023.0) * 255.0 / 5.0);
    floatBoard.writePwm(uint8_t(floatCounts));
    worst = std::max(worst, std::abs(coreCounts - floatCounts));
    ASSERT_LE(std::abs(coreCounts - floatCounts), 1) << "sample " << k;
  }
  ::testing::Test::RecordProperty("worst_pwm_count_difference", worst);
}

TEST(ClosedLoop, CoreWithinOnePwmCountOfFloatModelWindup) {
  expectCoreWithinOnePwmCountOfFloat(core::AntiWindup::kNone);
}
TEST(ClosedLoop, CoreWithinOnePwmCountOfFloatModelClampState) {
  expectCoreWithinOnePwmCountOfFloat(core::AntiWindup::kClampState);
}
TEST(ClosedLoop, CoreWithinOnePwmCountOfFloatModelConditional) {
  expectCoreWithinOnePwmCountOfFloat(core::AntiWindup::kConditional);
}

TEST(ClosedLoop, PlantMatchesItsClosedFormStepResponse) {
  // PWM held at 255 (5 V): y(t) = 5 (1 + (p2 e^{p1 t} - p1 e^{p2 t}) / (p1 - p2)), the poles of
  // 1 / (a s^2 + b s + 1) from the component values.
  hal::host::Board board({});
  const plant::RcLadder rc;
  const auto den = rc.denominator();
  const double disc = std::sqrt(den[1] * den[1] - 4 * den[0]);
  const double p1 = (-den[1] + disc) / (2 * den[0]), p2 = (-den[1] - disc) / (2 * den[0]);
  hal::Sample s;
  while (!board.waitForWork(s)) {
  }
  board.writePwm(255);
  for (int k = 1; k <= 100; ++k) {
    while (!board.waitForWork(s)) {
    }
    const double t = k * 0.1 - 720e-6;  // the board applies the PWM 720 us after the sample
    const double y = 5 * (1 + (p2 * std::exp(p1 * t) - p1 * std::exp(p2 * t)) / (p1 - p2));
    EXPECT_NEAR(board.plantOutput(), y, 1e-9) << t;
  }
}

}  // namespace

namespace {

// Records of r stepping at the given times (s), y following r exactly one sample later.
std::vector<telemetry::Record> stepRecords(double y0,
                                           const std::vector<std::pair<double, double>>& r,
                                           double end) {
  std::vector<telemetry::Record> records;
  double y = y0;
  for (int k = 0; k * 0.1 < end - 1e-9; ++k) {
    const double t = k * 0.1;
    double ref = r.front().second;
    for (const auto& [at, v] : r) {
      if (t >= at - 1e-9) ref = v;
    }
    records.push_back({t, ref, y, ref});
    y = ref;
  }
  return records;
}

}  // namespace

// The start is an edge from the first output, named so; a run that begins within the threshold
// of its reference has none there; a last edge shorter than kMeasuredEdgeS is no measurement.
TEST(EdgeReport, TheStartAndACutShortEnd) {
  const auto started = sim::findEdges(stepRecords(0, {{0, 3.5}, {6, 1}}, 12));
  ASSERT_EQ(started.size(), 2u);
  EXPECT_TRUE(started[0].isStart);
  EXPECT_EQ(sim::edgeHeading(started[0]), "t =   0.00 s  start y 0.00 -> r 3.50 V");
  EXPECT_EQ(sim::edgeHeading(started[1]), "t =   6.00 s  r 3.50 -> 1.00 V");
  EXPECT_FALSE(started[1].cutShort);

  // 3.43 V under a 3.5 V reference: 0.07 V, under the 0.2 V threshold (the percentages of such
  // a step were hundreds of %). The last edge has 0.5 s of records.
  const auto midRun = sim::findEdges(stepRecords(3.43, {{0, 3.5}, {6, 1}}, 6.5));
  ASSERT_EQ(midRun.size(), 1u);
  EXPECT_FALSE(midRun[0].isStart);
  EXPECT_TRUE(midRun[0].cutShort);
  const std::string table = sim::formatEdgeTable(midRun, sim::Basis::kTelemetry, nullptr, "board");
  EXPECT_NE(table.find("board: cut short by the end of the records after 0.5 s"), std::string::npos)
      << table;
  EXPECT_EQ(table.find("final"), table.find("final value: last sample")) << table;

  // 3 s without records inside an edge (a board that restarted, a monitor that reconnected).
  auto gap = stepRecords(0, {{0, 3.5}, {6, 1}}, 12);
  gap.erase(gap.begin() + 80, gap.begin() + 110);
  const auto gapped = sim::findEdges(gap);
  ASSERT_EQ(gapped.size(), 2u);
  EXPECT_TRUE(gapped[0].measured());
  EXPECT_TRUE(gapped[1].interrupted);
  EXPECT_NEAR(gapped[1].gapFrom, 7.9, 1e-9);
  EXPECT_NEAR(gapped[1].gapLength, 3.1, 1e-9);
  const std::string gappedTable =
      sim::formatEdgeTable(gapped, sim::Basis::kTelemetry, nullptr, "board");
  EXPECT_NE(gappedTable.find("board: interrupted, no records for 3.1 s from t = 7.90 s"),
            std::string::npos)
      << gappedTable;
}
