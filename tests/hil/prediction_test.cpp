// `lazo design`'s square-wave prediction (host/sim/prediction: the core's difference equation in
// double on the exact plant, no converters) against the real .hex in simavr, edge by edge: the
// seed's controller. Tolerance: 0.1 s (one sample) on settling, 0.5 % of the step on overshoot.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "host/hil/bounded_edges.hpp"
#include "host/lti/conversions.hpp"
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
      // The low edge never settles within its 6 s; the dip of 6.13 % of 1 V (Fig. 11: 6.18 %)
      // is 2.45 % of the 2.5 V step.
      EXPECT_FALSE(a.settlingTime);
      if (k > 1) {
        EXPECT_NEAR(a.overshootPercent, 6.13 / 2.5, 0.1);
      }
    }
  }
}

TEST(HilPrediction, ALoadIsPredictedAsTheLoadedLadderAndAsSimavrRunsIt) {
  // A 100 kOhm load from the start: the prediction on the scenario's load equals the prediction on
  // the loaded ladder built apart, from its nodal transfer function (1e-9 V at every sample).
  const double rl = 100e3;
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
  for (size_t k = 0; k < p.samples.size(); ++k) {
    ASSERT_NEAR(p.samples[k].y, q.samples[k].y, 1e-9) << k;
    ASSERT_NEAR(p.samples[k].u, q.samples[k].u, 1e-9) << k;
  }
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
    if (a.settlingTime) EXPECT_NEAR(*a.settlingTime, *b.settlingTime, 0.1001) << d.edges[k].t;
    EXPECT_NEAR(a.overshootPercent, b.overshootPercent, 0.5) << d.edges[k].t;
  }
}

}  // namespace
