// The state feedback on the real .hex in simavr (`ctl state-feedback`, here as `--controller
// state-feedback` saves it in the EEPROM): the targets of the design, each settling time against
// the edge's own time-optimal bound (host/control/time_optimal, an LP independent of the law), and
// the firmware's fixed point against a double model of the same law (host/control). Settling and
// steady error are measured on the plant's true output at the sampling instants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "firmware/core/reference.hpp"
#include "host/control/state_feedback.hpp"
#include "host/control/state_feedback_design.hpp"
#include "host/hil/bounded_edges.hpp"
#include "host/hil/controller_table.hpp"
#include "host/plant/disturbances.hpp"
#include "host/record/record_json.hpp"
#include "host/telemetry/telemetry_parser.hpp"
#include "tests/support/state_feedback_model.hpp"

namespace {

using namespace lazo;

// 24 s: the first edge from rest, then low, high, low; the high edge at 12 s and the low edge at
// 18 s follow a whole half period of the other level (the steady square wave).
constexpr double kDuration = 24;

sim::Scenario stateFeedbackOn(const plant::RcLadder& ladder, double noiseLsb = 0,
                              uint64_t noiseSeed = 1) {
  sim::Scenario s;
  s.duration = kDuration;
  s.plant = ladder;
  s.adcNoiseLsb = noiseLsb;
  s.noiseSeed = noiseSeed;
  // What `lazo hil --controller state-feedback` does: the image's record with the other law
  // selected, saved in the EEPROM at start.
  sim::ControllerOptions options;
  options.controllerText = "state-feedback";
  s.saved = options.resolve(s.image);
  return s;
}

struct Checked {
  hil::HilResult run;
  std::vector<telemetry::Record> samples;
  std::vector<hil::BoundedEdge> edges;
};

class HilStateFeedback : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::ifstream(hil::defaultFirmwarePath()).good())
        << "the firmware " << hil::defaultFirmwarePath() << " is missing (the AVR build)";
  }
  static Checked run(const sim::Scenario& s) {
    Checked c;
    c.run = hil::runHil(hil::hilConfigFor(s));
    c.samples = hil::samplesOf(c.run);
    control::BoundTable bounds(s.plant.model());
    c.edges = hil::boundedEdges(c.samples, bounds);
    return c;
  }
};

TEST_F(HilStateFeedback, RunsTheStateFeedbackTheBoardReports) {
  const Checked c = run(stateFeedbackOn(plant::RcLadder()));
  ASSERT_EQ(c.run.telemetry.records.size(), 240u);
  EXPECT_EQ(c.run.telemetry.rejected.size(), 0u);
  // The telemetry's y is the ADC code of the same sampling instant, printed with two decimals.
  for (size_t k = 0; k < c.samples.size(); ++k) {
    ASSERT_NEAR(c.run.telemetry.records[k].y, c.samples[k].y, 0.0101) << k;
  }
  ASSERT_EQ(c.edges.size(), 4u);
}

TEST_F(HilStateFeedback, NominalPlantMeetsItsTargets) {
  // Targets (issue 11): steady high edge <= 2.95 s, low <= 3.75 s (1.10x the bounds 2.69 s and
  // 3.43 s of reference-numbers.md), overshoot < 1 % of the step, steady error <= 2 ADC counts.
  const Checked c = run(stateFeedbackOn(plant::RcLadder()));
  const hil::SteadyEdges steady = hil::steadyEdges(c.edges);
  ASSERT_TRUE(steady.high && steady.low);
  ASSERT_TRUE(steady.high->edge.metrics.settlingTime && steady.low->edge.metrics.settlingTime);
  EXPECT_LE(*steady.high->edge.metrics.settlingTime, 2.95);
  EXPECT_LE(*steady.low->edge.metrics.settlingTime, 3.75);
  EXPECT_NEAR(steady.high->bound, 2.69, 0.0051);
  EXPECT_NEAR(steady.low->bound, 3.43, 0.0051);
  for (const auto& e : c.edges) {
    EXPECT_LT(e.edge.metrics.overshootPercent, 1.0) << e.edge.t;
    EXPECT_LE(std::fabs(e.steadyErrorCounts), 2.0) << e.edge.t;
    ASSERT_TRUE(e.ratio) << e.edge.t;
    // No law settles faster than the bound, rounded up to the next 0.1-s sample.
    EXPECT_GE(*e.edge.metrics.settlingTime, e.bound - 1e-9) << e.edge.t;
  }
  RecordProperty("high_settling_ms",
                 int(std::lround(*steady.high->edge.metrics.settlingTime * 1e3)));
  RecordProperty("low_settling_ms", int(std::lround(*steady.low->edge.metrics.settlingTime * 1e3)));
}

// Switched to in mid-edge (13 s: the PI has driven u to 5 V on the rising edge at 12 s), the state
// feedback starts from the measured output and no disturbance (the output is far from the input's
// level): the edges after it meet the same targets as from a start at rest (1.10x their bounds,
// steady error <= 2 ADC counts). A start that took d = y - u had d at -1.25 V there, an offset of
// 0.14 V that its slow estimate kept for minutes.
TEST_F(HilStateFeedback, ASwitchInMidEdgeLeavesNoOffset) {
  sim::Scenario s;
  s.duration = 48;
  s.sends = {{13.0, "ctl state-feedback\n"}};
  const Checked c = run(s);
  ASSERT_EQ(c.edges.size(), 8u);
  for (const auto& e : c.edges) {
    if (e.edge.t < 17) continue;  // the PI's edges and the one the switch cut
    ASSERT_TRUE(e.ratio) << e.edge.t;
    EXPECT_LE(*e.ratio, 1.10) << e.edge.t;
    EXPECT_LE(std::fabs(e.steadyErrorCounts), 2.0) << e.edge.t;
  }
}

// The 16 corners with the nominal design (the image's constants): every edge within `limit` x
// that corner's bound, overshoot < 2 % of the step; returns the worst ratio.
double expectEveryCornerWithinTenPercent(double noiseLsb, uint64_t seed = 1, double limit = 1.10) {
  // Their bounds once a process (hil::PlantCorners): the ten-sequence test below reuses them.
  static hil::PlantCorners plants(plant::RcLadder(), 0.2);
  double worst = 0;
  for (size_t i = 0; i < plants.corners.size(); ++i) {
    const plant::RcLadder& corner = plants.corners[i];
    const hil::HilResult r =
        hil::runHil(hil::hilConfigFor(stateFeedbackOn(corner, noiseLsb, seed)));
    const std::vector<hil::BoundedEdge> edges =
        hil::boundedEdges(hil::samplesOf(r), plants.cornerBounds[i]);
    EXPECT_EQ(edges.size(), 4u);
    for (const auto& e : edges) {
      const std::string where = "R1 " + std::to_string(corner.r1) + " R2 " +
                                std::to_string(corner.r2) + " C1 " + std::to_string(corner.c1) +
                                " C2 " + std::to_string(corner.c2) + " edge at " +
                                std::to_string(e.edge.t) + " s";
      if (!e.ratio) {
        ADD_FAILURE() << where << ": never settles";
        continue;
      }
      EXPECT_LE(*e.ratio, limit) << where;
      EXPECT_LT(e.edge.metrics.overshootPercent, 2.0) << where;
      worst = std::max(worst, *e.ratio);
    }
  }
  return worst;
}

TEST_F(HilStateFeedback, EveryCornerWithinTenPercentOfItsOwnBound) {
  RecordProperty("worst_ratio_permille",
                 int(std::lround(expectEveryCornerWithinTenPercent(0) * 1000)));
}

// The same with 2 LSB rms of noise on A2 (`--adc-noise 2`) over ten noise sequences: the
// firmware averages a burst of four conversions a sample (board::kOutputConversions), which
// halves it. Within 1.25x, not the 1.10x of the noise-free runs: the price of the integral
// action (disturbance estimate 2.4 s; with the 45-min one of before 1.10x held, and a 47-kOhm
// load stayed 112 mV low): the fastest corner's falling edge took 1.23x on the worst of these
// sequences (1.19x on the table's, 1.05x their median: `lazo hil --table --adc-noise 2
// --noise-seeds 10`).
TEST_F(HilStateFeedback, EveryCornerWithinTwentyFivePercentWithTwoLsbOfNoiseOverTenSeeds) {
  std::vector<double> worst;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    worst.push_back(expectEveryCornerWithinTenPercent(2.0, seed, 1.25));
  }
  std::sort(worst.begin(), worst.end());
  RecordProperty("worst_ratio_permille", int(std::lround(worst.back() * 1000)));
  std::printf(
      "[ state feedback ] 16 corners of +-20 %% parts, 2 LSB rms ADC noise, 10 noise sequences: "
      "worst edge %.3fx its bound (median of the sequences' worst %.3fx)\n",
      worst.back(), 0.5 * (worst[4] + worst[5]));
}

// `lazo hil --table --adc-noise 2 --noise-seeds 3`: each figure the worst of the three sequences,
// the median beside; against three tables of one sequence each.
TEST_F(HilStateFeedback, TheTablesNoisyFiguresAreTheWorstOfTheirSeeds) {
  const sim::Scenario base;
  const std::vector<hil::Contender> sf = {hil::contenderNamed("state-feedback", base.settings())};
  hil::TableOptions o;
  o.adcNoiseLsb = 2;
  o.seeds = 3;
  const auto merged = hil::controllerTable(sf, base, hil::defaultFirmwarePath(), o);
  ASSERT_EQ(merged.size(), 1u);
  o.seeds = 1;
  std::vector<double> low;
  for (uint64_t k = 0; k < 3; ++k) {
    sim::Scenario s = base;
    s.noiseSeed = base.noiseSeed + k;
    const auto one = hil::controllerTable(sf, s, hil::defaultFirmwarePath(), o);
    ASSERT_TRUE(one[0].low.worst && one[0].low.worst->ratio);
    low.push_back(*one[0].low.worst->ratio);
  }
  const auto& m = merged[0].low;
  ASSERT_TRUE(m.worst && m.worst->ratio);
  EXPECT_DOUBLE_EQ(*m.worst->ratio, *std::max_element(low.begin(), low.end()));
  ASSERT_EQ(m.worstRatios.size(), 3u);
  std::sort(low.begin(), low.end());
  EXPECT_DOUBLE_EQ(hil::medianRatio(m.worstRatios), low[1]);
  // The median of an even count, and never settling counted as the largest.
  EXPECT_DOUBLE_EQ(hil::medianRatio({1.2, 1.0, 1.1, 1.3}), 1.15);
  EXPECT_TRUE(std::isnan(hil::medianRatio({1.0, std::nan(""), std::nan("")})));
  EXPECT_THROW(hil::controllerTable(sf, base, hil::defaultFirmwarePath(),
                                    [] {
                                      hil::TableOptions t;
                                      t.seeds = 2;  // no noise
                                      return t;
                                    }()),
               std::invalid_argument);
}

TEST_F(HilStateFeedback, TwoLsbOfAdcNoiseStillWithinTenPercent) {
  // 2 LSB rms Gaussian noise on A2 (`--adc-noise 2`), three noise sequences, the nominal plant
  // (the firmware averages four conversions a sample).
  for (uint64_t seed : {1, 2, 3}) {
    const Checked c = run(stateFeedbackOn(plant::RcLadder(), 2.0, seed));
    ASSERT_EQ(c.edges.size(), 4u);
    for (const auto& e : c.edges) {
      ASSERT_TRUE(e.ratio) << "seed " << seed << " edge at " << e.edge.t;
      EXPECT_LE(*e.ratio, 1.10) << "seed " << seed << " edge at " << e.edge.t;
    }
  }
}

TEST_F(HilStateFeedback, FixedPointWithinOnePwmCountOfTheDoubleModel) {
  // The whole 48-s experiment: at every sample the count the .hex wrote (telemetry u = 5 c / 255,
  // two decimals, one value per count) against the model's nearest PWM level for the ADC code the
  // firmware read (the rounded mean of the codes the harness gave its burst of conversions, taken
  // at its mid-point), the model then taking the count applied, so both follow one trajectory.
  sim::Scenario s = stateFeedbackOn(plant::RcLadder());
  s.duration = 48;
  const Checked c = run(s);
  ASSERT_EQ(c.samples.size(), 480u);
  control::StateFeedbackLaw law(test::quantisedModelOf(s.saved->controller.stateFeedback));
  const double lsb = 5.0 / 1024;
  const auto counts = [](double volts) {  // PWM count c of a level 4 (c + 1) LSB, nearest
    const long n = std::lround(volts / (5.0 / 1024) / 4);
    return n <= 1 ? 0 : (n >= 256 ? 255 : int(n - 1));
  };
  int worst = 0, differing = 0;
  ASSERT_GE(c.run.outputCodes.size(), c.samples.size());
  for (size_t k = 0; k < c.samples.size(); ++k) {
    const int code = c.run.outputCodes[k];
    const double y = (code + 0.5) * lsb;
    if (k == 0) law.initialise(y, 0);  // the board starts at rest with the output at 0
    const double r = core::squareWaveQ1(uint32_t(k)) * 5.0 / 2046;
    ASSERT_NEAR(r, c.samples[k].r, 0.005) << k;
    const int firmware = int(std::lround(c.samples[k].u * 255 / 5));
    ASSERT_NEAR(firmware * 5.0 / 255, c.samples[k].u, 0.0051) << k;
    const int model = counts(law.output(r, y));
    law.update(core::pwmToLsbQ16(uint8_t(firmware)) / 65536.0 * lsb);
    worst = std::max(worst, std::abs(model - firmware));
    differing += model != firmware;
    EXPECT_LE(std::abs(model - firmware), 1) << "sample " << k;
  }
  RecordProperty("worst_pwm_count_difference", worst);
  RecordProperty("samples_differing", differing);
}

TEST_F(HilStateFeedback, DesignForAnotherLadderWithinFifteenPercent) {
  // R1 4.7 k, C1 220 uF, R2 10 k, C2 100 uF: its own design (the default weights), converted to
  // the firmware's formats as `lazo design --controller state-feedback` does, saved in the
  // EEPROM; every edge within 1.15x of that ladder's bound.
  const plant::RcLadder other{4700, 10000, 220e-6, 100e-6};
  const control::StateFeedbackDesign d =
      control::designStateFeedback(other.model(), control::defaultLadderWeights());
  record::StateFeedbackValues v;
  const Eigen::MatrixXd aMinusI = d.a - Eigen::MatrixXd::Identity(2, 2);
  for (int i = 0; i < 4; ++i) v.aMinusI[i] = aMinusI(i / 2, i % 2);
  for (int i = 0; i < 2; ++i) v.b[i] = d.b(i);
  for (int i = 0; i < 3; ++i) v.m[i] = d.m(i);
  for (int i = 0; i < 3; ++i) v.p[i] = d.pRow(i);
  v.kr = d.kr;
  v.gy = d.gy;
  sim::Scenario s = stateFeedbackOn(other);
  s.saved->controller.stateFeedback = record::toFixedPoint(v);
  // Not the seed plant's constants: the test would prove nothing if they were.
  ASSERT_NE(s.saved->controller.stateFeedback.kr, s.image.controller.stateFeedback.kr);
  const Checked c = run(s);
  ASSERT_EQ(c.edges.size(), 4u);
  for (const auto& e : c.edges) {
    ASSERT_TRUE(e.ratio) << e.edge.t;
    EXPECT_LE(*e.ratio, 1.15) << e.edge.t;
    EXPECT_LT(e.edge.metrics.overshootPercent, 1.0) << e.edge.t;
  }
}

}  // namespace

// Issue 25: integral action that rejects loads and offsets. At a constant 2.5 V (`ref 2.5` at
// 0 s), a disturbance switched in at 20 s (`--load R@20`, `--input-offset V@20`), 40 s recorded
// after it: back within 2 % of r within 5 s and within one ADC count (5/1024 V) within 30 s,
// staying there to the end, on the plant's true output at the samples (control::rejection), at
// the nominal parts and the 16 corners of +-20 %. Before: 100 kOhm left 54 mV after 60 s,
// 47 kOhm 112 mV, an offset of -0.2 V 24 mV for good.
namespace {
constexpr double kDisturbedAt = 20;

control::Rejection rejectionOn(const plant::RcLadder& ladder, const plant::Disturbance& d) {
  sim::Scenario s = stateFeedbackOn(ladder);
  s.duration = kDisturbedAt + 40.05;
  s.sends = {{0, "ref 2.5\n"}};
  s.disturbances.events = {d};
  const hil::HilResult run = hil::runHil(hil::hilConfigFor(s));
  control::ExperimentResult r;
  for (const auto& x : hil::samplesOf(run)) {
    r.t.push_back(x.t);
    r.r.push_back(2.5);
    r.y.push_back(x.y);
  }
  EXPECT_EQ(r.t.size(), 600u);
  for (const auto& line : run.telemetry.replies) {  // no fault latched (it would drive u to 0)
    const auto f = telemetry::replyFields(line.text);
    EXPECT_FALSE(f.at("tag") == "fault" && !f.count("ok") && f.at("f") != "none") << line.text;
  }
  return control::rejection(r, kDisturbedAt);
}

TEST_F(HilStateFeedback, RejectsLoadsAndOffsetsAtEveryCorner) {
  using plant::Disturbance;
  std::vector<plant::RcLadder> plants{plant::RcLadder()};
  for (const auto& c : control::toleranceCorners(plant::RcLadder(), 0.2)) plants.push_back(c);
  const std::vector<std::pair<const char*, Disturbance>> cases = {
      {"load_100k", {Disturbance::Kind::kLoad, kDisturbedAt, 100e3}},
      {"load_47k", {Disturbance::Kind::kLoad, kDisturbedAt, 47e3}},
      {"offset_plus", {Disturbance::Kind::kInputOffset, kDisturbedAt, 0.2}},
      {"offset_minus", {Disturbance::Kind::kInputOffset, kDisturbedAt, -0.2}}};
  for (const auto& c : cases) {
    double worstBand = 0, worstCount = 0, nominalBand = 0, nominalCount = 0;
    for (size_t i = 0; i < plants.size(); ++i) {
      const control::Rejection j = rejectionOn(plants[i], c.second);
      const std::string where = std::string(c.first) + (i == 0 ? " nominal" : " corner ") +
                                (i == 0 ? "" : std::to_string(i - 1));
      ASSERT_TRUE(j.backInBand && j.withinOneCount) << where << ": never back";
      EXPECT_LE(*j.backInBand, 5.0) << where;
      EXPECT_LE(*j.withinOneCount, 30.0) << where;
      if (i == 0) nominalBand = *j.backInBand, nominalCount = *j.withinOneCount;
      worstBand = std::max(worstBand, *j.backInBand);
      worstCount = std::max(worstCount, *j.withinOneCount);
    }
    RecordProperty(std::string(c.first) + "_nominal_band_ms", int(std::lround(nominalBand * 1e3)));
    RecordProperty(std::string(c.first) + "_nominal_count_ms",
                   int(std::lround(nominalCount * 1e3)));
    RecordProperty(std::string(c.first) + "_worst_band_ms", int(std::lround(worstBand * 1e3)));
    RecordProperty(std::string(c.first) + "_worst_count_ms", int(std::lround(worstCount * 1e3)));
    std::printf(
        "[ rejection ] %s: back in the 2 %% band %.1f s nominal, %.1f s worst corner; within one "
        "count %.1f s / %.1f s\n",
        c.first, nominalBand, worstBand, nominalCount, worstCount);
  }
}

// The square wave with a 100 kOhm load across C2 from the start (DC gain 0.835: 3.5 V needs
// 4.19 V): at the nominal parts every edge settles within 2 % before the next one, the first
// (from rest, while the estimate learns the load) included; before, no edge settled (the output
// 54 mV low). At the corners the edges that do not settle are counted and printed, not
// asserted: at the slow ones (R up, C down) the rising edge's bang and the integral action's
// rest after it (3 s) fill the half period, so the estimate carried from 1 V (a load's d
// scales with the level) leaves 3.5 V about 70 mV low, on the band's edge.
TEST_F(HilStateFeedback, SquareWaveUnderAHundredKiloOhmLoadSettlesEveryEdge) {
  std::vector<plant::RcLadder> plants{plant::RcLadder()};
  for (const auto& c : control::toleranceCorners(plant::RcLadder(), 0.2)) plants.push_back(c);
  double worst = 0;
  int unsettledAtCorners = 0;
  for (size_t i = 0; i < plants.size(); ++i) {
    sim::Scenario s = stateFeedbackOn(plants[i]);
    s.duration = 48;
    s.disturbances.events = {{plant::Disturbance::Kind::kLoad, 0, 100e3}};
    const hil::HilResult run = hil::runHil(hil::hilConfigFor(s));
    control::BoundTable bounds(plant::loadedModel(plants[i], 100e3));
    const auto edges = hil::boundedEdges(hil::samplesOf(run), bounds);
    ASSERT_EQ(edges.size(), 8u);
    for (const auto& e : edges) {
      if (i > 0) {
        unsettledAtCorners += !e.ratio;
        continue;
      }
      ASSERT_TRUE(e.ratio) << "nominal edge at " << e.edge.t << ": never settles";
      worst = std::max(worst, *e.ratio);
    }
  }
  RecordProperty("nominal_worst_ratio_to_loaded_bound_permille", int(std::lround(worst * 1000)));
  RecordProperty("corner_edges_unsettled", unsettledAtCorners);
  std::printf(
      "[ 100 kOhm square wave ] nominal: every edge settles, worst %.3fx the loaded plant's "
      "bound; corners: %d of 128 edges unsettled\n",
      worst, unsettledAtCorners);
}

// The nominal tracking figures of issue 25: the steady rising edge within 1.03x of its bound,
// the falling within 1.05x, noise-free; with 2 LSB of noise over ten sequences the worst printed.
TEST_F(HilStateFeedback, NominalEdgesWithinThreeAndFivePercentOfTheBound) {
  for (uint64_t seed = 0; seed <= 10; ++seed) {
    const Checked c = run(stateFeedbackOn(plant::RcLadder(), seed == 0 ? 0.0 : 2.0, seed));
    const hil::SteadyEdges steady = hil::steadyEdges(c.edges);
    ASSERT_TRUE(steady.high && steady.low && steady.high->ratio && steady.low->ratio);
    if (seed == 0) {
      EXPECT_LE(*steady.high->ratio, 1.03);
      EXPECT_LE(*steady.low->ratio, 1.05);
      RecordProperty("high_permille", int(std::lround(*steady.high->ratio * 1000)));
      RecordProperty("low_permille", int(std::lround(*steady.low->ratio * 1000)));
    }
    std::printf("[ nominal ] noise %s seed %d: rising %.3fx, falling %.3fx\n",
                seed == 0 ? "0" : "2 LSB", int(seed), *steady.high->ratio, *steady.low->ratio);
  }
}

}  // namespace
