// `lazo design`'s square-wave prediction (host/sim/prediction: the core's difference equation in
// double on the exact plant, no converters) against the real .hex in simavr, edge by edge: the
// seed's controller. Tolerance: 0.1 s (one sample) on settling, 0.5 % of the step on overshoot.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "host/hil/bounded_edges.hpp"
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

}  // namespace
