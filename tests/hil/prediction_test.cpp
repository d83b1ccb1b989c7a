// `lazo design`'s square-wave prediction (host/sim/prediction: the host-native run, the core's
// own law in its fixed point with the UNO's converters) against the real .hex in simavr: edge
// by edge for the seed's controller (tolerance 0.1 s, one sample, on settling; 0.5 % of the step
// on overshoot), and sample by sample within one ADC count for both laws, both anti-windup
// extremes and three ladders.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "host/design/experiment_search.hpp"
#include "host/hil/bounded_edges.hpp"
#include "host/lti/conversions.hpp"
#include "host/record/record_json.hpp"
#include "host/sim/host_run.hpp"
#include "host/sim/prediction.hpp"

namespace {

using namespace lazo;

TEST(HilPrediction, SeedControllerAsPredicted) {
  ASSERT_TRUE(std::ifstream(hil::defaultFirmwarePath()).good()) << "the AVR build is missing";
  const sim::Scenario s;  // the seed's experiment: 48 s, the image's PI (K 1.5996, z0 0.9594)
  const sim::Prediction p = sim::predictExperiment(s);
  const hil::HilResult run = hil::runHil(hil::hilConfigFor(s));
  const auto measured = sim::findEdges(hil::samplesOf(run));
  const auto printed = sim::findEdges(run.telemetry.records);  // what `lazo hil` reports
  ASSERT_EQ(p.edges.size(), 8u);
  ASSERT_EQ(measured.size(), p.edges.size());
  ASSERT_EQ(printed.size(), p.edges.size());
  for (size_t k = 1; k < p.edges.size(); ++k) {
    const auto& a = p.edges[k].metrics;
    for (const auto* edges : {&measured, &printed}) {
      const auto& b = (*edges)[k].metrics;
      const bool isPrinted = edges == &printed;
      ASSERT_EQ(bool(a.settlingTime), bool(b.settlingTime)) << p.edges[k].t << " " << isPrinted;
      if (a.settlingTime) {
        EXPECT_NEAR(*a.settlingTime, *b.settlingTime, 0.1001) << p.edges[k].t;
      }
      EXPECT_NEAR(a.overshootPercent, b.overshootPercent, 0.5) << p.edges[k].t << " " << isPrinted;
    }
    if (p.edges[k].to > p.edges[k].from) {
      // Seed Fig. 11: the high edge settles in 4.1 s (reference-numbers.md: 4.09 s).
      ASSERT_TRUE(a.settlingTime);
      EXPECT_NEAR(*a.settlingTime, 4.1, 0.1001);
    } else {
      // The low edge never settles within its 6 s; Fig. 11's dip (Simulink, no converters) is
      // 6.18 % of 1 V, 2.47 % of the 2.5 V step; the firmware's, with the ADC's and the PWM's
      // steps, 2.24-2.28 %: within 0.3 % of the step.
      EXPECT_FALSE(a.settlingTime);
      if (k > 1) {
        EXPECT_NEAR(a.overshootPercent, 6.18 / 2.5, 0.3);
      }
    }
  }
}

// The plant's output at every sampling instant, predicted and in simavr: within one ADC count
// (5 V / 1024). The prediction's y is the exact plant output at k Ts; simavr's the plant's at the
// start of each A2 burst.
// counts: the tolerance in ADC counts (one, but where a high gain is stated).
void expectWithinOneCount(const sim::Scenario& s, const std::string& what,
                          hil::HilResult* out = nullptr, double counts = 1) {
  const sim::Prediction p = sim::predictExperiment(s);
  hil::HilResult local;
  hil::HilResult& run = out ? *out : local;
  run = hil::runHil(hil::hilConfigFor(s));
  ASSERT_GE(run.outputVolts.size(), p.samples.size()) << what;
  double worst = 0;
  for (size_t k = 0; k < p.samples.size(); ++k) {
    worst = std::max(worst, std::fabs(p.samples[k].y - run.outputVolts[k]));
    ASSERT_LE(std::fabs(p.samples[k].y - run.outputVolts[k]), counts * 5.0 / 1024)
        << what << ", k " << k;
  }
  std::printf("[ prediction ] %s: %zu samples, largest difference from simavr %.2f mV\n",
              what.c_str(), p.samples.size(), worst * 1e3);
}

TEST(HilPrediction, WithinOneAdcCountOfTheFirmwareAtEverySample) {
  ASSERT_TRUE(std::ifstream(hil::defaultFirmwarePath()).good()) << "the AVR build is missing";
  sim::Scenario s;  // the seed's experiment, the image's PI
  expectWithinOneCount(s, "the image's PI");
  // Issue 25: `lazo design --settling 6 --overshoot 2 --anti-windup conditional`, whose
  // double-arithmetic prediction saturated at 5.0012 V and said 4.7 s where the firmware took 4.2.
  // The other settings saved in the board's EEPROM at start, as `lazo hil --gain ...` does.
  core::Settings saved = s.image;
  saved.controller = record::piRecord(1.50827, 0.959367, core::AntiWindup::kConditional);
  s.saved = saved;
  expectWithinOneCount(s, "PI K 1.50827, conditional anti-windup");
  saved.controller = record::piRecord(2.2, 0.95, core::AntiWindup::kClampState);
  s.saved = saved;
  s.plant = plant::RcLadder{22e3, 10e3, 47e-6, 100e-6};
  expectWithinOneCount(s, "PI K 2.2 clamp-state on R1 22k C1 47u R2 10k C2 100u");
  sim::ControllerOptions sf;
  sf.controllerText = "state-feedback";
  sim::Scenario f;
  f.saved = sf.resolve(f.image);
  // The state feedback turns one ADC count of y into about 18 PWM counts of u: where the two
  // boards' conversions round a count apart its plant output moves apart by up to 1.01 counts
  // (4.92 mV at 24.7 s since issue 25's path to the PWM write, 1.6 us shorter; 4.45 mV before).
  expectWithinOneCount(f, "the image's state feedback", nullptr, 1.02);
  f.plant = plant::RcLadder{4.7e3, 4.7e3, 220e-6, 220e-6};
  expectWithinOneCount(f, "the state feedback on R1 = R2 4.7k, C1 = C2 220u");
}

TEST(HilPrediction, ALoadIsPredictedAsTheLoadedLadderAndAsSimavrRunsIt) {
  // A 470 kOhm load from the start (a 100 kOhm one latches the firmware's stuck check, which the
  // host-native prediction runs and a model's does not): the prediction on the scenario's load
  // against the prediction on the loaded ladder built apart, from its nodal transfer function,
  // whose law runs in double arithmetic: within two ADC counts of y and two PWM counts of u.
  const double rl = 470e3;
  sim::Scenario s;
  s.disturbances.events = {{plant::Disturbance::Kind::kLoad, 0, rl}};
  const plant::RcLadder& l = s.plant;
  const double d0 = l.r1 + l.r2 + rl;
  const lti::StateSpace loaded = lti::toStateSpace(lti::TransferFunction::fromCoefficients(
      {rl / d0},
      {l.r1 * l.r2 * l.c1 * l.c2 * rl / d0,
       (l.r1 * l.c1 * rl + l.r1 * l.c2 * rl + l.r2 * l.c2 * rl + l.r1 * l.r2 * l.c1) / d0, 1.0}));
  const sim::Prediction p = sim::predictExperiment(s);
  const sim::Prediction q = sim::predictExperiment(sim::Scenario(), 0.2, &loaded);
  ASSERT_EQ(p.samples.size(), q.samples.size());
  double worstY = 0, worstU = 0;
  for (size_t k = 0; k < p.samples.size(); ++k) {
    worstY = std::max(worstY, std::fabs(p.samples[k].y - q.samples[k].y));
    worstU = std::max(worstU, std::fabs(p.samples[k].u - q.samples[k].u));
  }
  std::printf("[ prediction ] 470 kOhm load: fixed point against double, y %.2f mV, u %.2f mV\n",
              worstY * 1e3, worstU * 1e3);
  EXPECT_LE(worstY, 2 * 5.0 / 1024);
  EXPECT_LE(worstU, 2 * 5.0 / 255);
  // And as the real .hex meets it in simavr, a 470 kOhm load switched in at 8.05 s (the 100 kOhm
  // latches the firmware's stuck check, which the prediction does not model): the edges'
  // settling within a sample, their overshoot within 0.5 % of the step, as without a load.
  ASSERT_TRUE(std::ifstream(hil::defaultFirmwarePath()).good()) << "the AVR build is missing";
  s.disturbances.events = {{plant::Disturbance::Kind::kLoad, 8.05, 470e3}};
  const sim::Prediction d = sim::predictExperiment(s);
  const auto measured = sim::findEdges(hil::samplesOf(hil::runHil(hil::hilConfigFor(s))));
  ASSERT_EQ(measured.size(), d.edges.size());
  for (size_t k = 1; k < d.edges.size(); ++k) {
    const auto& a = d.edges[k].metrics;
    const auto& b = measured[k].metrics;
    ASSERT_EQ(bool(a.settlingTime), bool(b.settlingTime)) << d.edges[k].t;
    if (a.settlingTime) {
      EXPECT_NEAR(*a.settlingTime, *b.settlingTime, 0.1001) << d.edges[k].t;
    }
    EXPECT_NEAR(a.overshootPercent, b.overshootPercent, 0.5) << d.edges[k].t;
  }
}

// Issue 25: the PI `lazo design` returns (design::searchedSettings of its search, the record it
// writes) on the lab's parts and two other ladders, saved on the board as `lazo tune --settings`
// would: the real .hex runs it within one ADC count of the prediction at every sample, and the
// edges simavr measured (the independent reference: the firmware itself) meet the specs (5 s
// settling within the 2 % band, overshoot below 5 %) wherever the time-optimal bounds allow; where
// they do not, the search's reason names the bound.
TEST(HilPrediction, TheDesignsSearchedPiRunsAsPredictedAndMeetsTheSpecsTheBoundsAllow) {
  ASSERT_TRUE(std::ifstream(hil::defaultFirmwarePath()).good()) << "the AVR build is missing";
  struct Case {
    const char* what;
    plant::RcLadder ladder;
    double halfPeriod;  // s
    bool boundsAllow;
  };
  const Case cases[] = {
      {"the lab's parts", plant::RcLadder{}, 6, true},
      {"R1 = R2 4.7k, C1 = C2 47u", plant::RcLadder{4.7e3, 4.7e3, 47e-6, 47e-6}, 6, true},
      {"R1 22k C1 100u, R2 22k C2 100u (slow)", plant::RcLadder{22e3, 22e3, 100e-6, 100e-6}, 12,
       false},
  };
  const double settling = 5, overshoot = 0.05;  // lazo design's default specs (the seed's)
  for (const Case& c : cases) {
    sim::Scenario s;
    s.plant = c.ladder;
    s.image.squareHalfPeriodSamples = record::halfPeriodSamples(c.halfPeriod, "half period");
    s.duration = 8 * c.halfPeriod;
    const design::PiSearch search = design::searchPiForExperiment(s, settling, overshoot);
    s.saved = design::searchedSettings(search, s.image);
    const std::string what = std::string(c.what) + ": " + record::describe(s.saved->controller);
    // What the firmware measured, its telemetry's y, within one ADC count line by line (one count
    // shows as at most one 10-mV step of the two-decimal print), as
    // Hil.SameTelemetryAsHostNativeLineByLine; the plant output between them within 1.5 counts
    // (where the boards' conversions round a count apart the PI moves u by K x 0.25 PWM counts:
    // 1.04 counts on the lab's parts, 1.29 on the 4.7k/47u ladder's first rise).
    hil::HilResult run;
    expectWithinOneCount(s, what, &run, 1.5);
    if (::testing::Test::HasFatalFailure()) return;
    const auto host = sim::runHostNative(s);
    ASSERT_EQ(host.telemetry.records.size(), run.telemetry.records.size()) << what;
    double worst = 0;
    for (size_t k = 0; k < run.telemetry.records.size(); ++k) {
      worst = std::max(worst, std::fabs(run.telemetry.records[k].y - host.telemetry.records[k].y));
    }
    EXPECT_LE(worst, 0.0101) << what;
    std::printf("[ prediction ]   telemetry y: largest difference %.0f mV\n", worst * 1e3);
    EXPECT_EQ(search.limits.empty(), c.boundsAllow) << what;
    bool meets = true;
    for (const auto& e : sim::findEdges(hil::samplesOf(run))) {
      if (e.isStart) continue;
      const design::EdgeVerdict v = design::verdict(e, settling, overshoot);
      std::printf("[ prediction ]   edge at %.1f s: settling %s, overshoot %.2f %%\n", e.t,
                  v.settles ? std::to_string(*e.metrics.settlingTime).c_str() : "never",
                  v.overshootPercent);
      meets = meets && v.settlingOk && v.overshootOk;
    }
    EXPECT_EQ(meets, search.best.score.meets) << what;
    if (c.boundsAllow) {
      EXPECT_TRUE(meets) << what;
    } else {
      ASSERT_FALSE(search.limits.empty()) << what;
      EXPECT_NE(search.limits.front().find("time-optimal bound"), std::string::npos) << what;
    }
  }
}

}  // namespace
