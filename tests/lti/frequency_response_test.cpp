// Margins against published values and analytic results.
#include "host/lti/frequency_response.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "host/lti/discretize.hpp"

namespace lazo {
namespace lti {
namespace {

using Tf = TransferFunction;

TEST(LtiMargins, PublishedThirdOrderLoop) {
  // tf(24, [1 6 11 6]) (MATLAB/Octave margin example): GM 2.50 at 3.32 rad/s, PM 35.43 deg at
  // 2.06 rad/s. Analytically the phase crossover is sqrt(11) and GM = (6*11 - 6)/24 = 2.5.
  const Margins m = margins(Tf::fromCoefficients({24}, {1, 6, 11, 6}));
  ASSERT_TRUE(m.gainMargin && m.phaseMargin);
  EXPECT_NEAR(*m.gainMargin, 2.5, 1e-9);
  EXPECT_NEAR(*m.phaseCrossover, std::sqrt(11.0), 1e-9);
  EXPECT_NEAR(*m.phaseMargin, 35.43, 0.005);
  EXPECT_NEAR(*m.gainCrossover, 2.06, 0.005);
  EXPECT_TRUE(m.closedLoopStable);
}

TEST(LtiMargins, PublishedThirdOrderLoopAfterZoh) {
  // The same loop discretised by ZOH at 0.3 s (MATLAB margin(c2d(G, 0.3))): GM 1.41, PM 18.60 deg.
  const Margins m = margins(c2d(Tf::fromCoefficients({24}, {1, 6, 11, 6}), 0.3));
  ASSERT_TRUE(m.gainMargin && m.phaseMargin);
  EXPECT_NEAR(*m.gainMargin, 1.41, 0.005);
  EXPECT_NEAR(*m.phaseMargin, 18.60, 0.005);
  EXPECT_LT(*m.phaseCrossover, kPi / 0.3);
}

TEST(LtiMargins, TypeOneSecondOrderHasInfiniteGainMargin) {
  // L = 1/(s (s + 1)): |L(jw)| = 1 at w^2 = (sqrt(5) - 1)/2, PM = 90 - atan(wc); the phase only
  // tends to -180 deg, so the GM is infinite (reported as empty, not a large number).
  const Margins m = margins(Tf::fromCoefficients({1}, {1, 1, 0}));
  const double wc = std::sqrt((std::sqrt(5.0) - 1) / 2);
  ASSERT_TRUE(m.phaseMargin);
  EXPECT_NEAR(*m.gainCrossover, wc, 1e-9);
  EXPECT_NEAR(*m.phaseMargin, 90 - std::atan(wc) * 180 / kPi, 1e-7);
  EXPECT_FALSE(m.gainMargin);
  EXPECT_TRUE(m.phaseCrossovers.empty());
}

TEST(LtiMargins, DiscreteIntegratorCrossesAtNyquist) {
  // L = K T/(z - 1): L(-1) = -K T/2, so GM = 2/(K T) at pi/T; the closed-loop pole 1 - K T
  // reaches -1 at that gain.
  const double k = 4, ts = 0.1;
  const Margins m = margins(Tf::fromCoefficients({k * ts}, {1, -1}, ts));
  ASSERT_TRUE(m.gainMargin);
  EXPECT_NEAR(*m.gainMargin, 2 / (k * ts), 1e-9);
  EXPECT_NEAR(*m.phaseCrossover, kPi / ts, 1e-9);
  // |L(e^{jwT})| = 1 where |e^{jwT} - 1| = 2 sin(wT/2) = K T; PM = 90 - wT/2 (deg).
  const double wc = 2 * std::asin(k * ts / 2) / ts;
  ASSERT_TRUE(m.phaseMargin);
  EXPECT_NEAR(*m.gainCrossover, wc, 1e-9);
  EXPECT_NEAR(*m.phaseMargin, 90 - wc * ts / 2 * 180 / kPi, 1e-7);
}

TEST(LtiMargins, UnstableLoopIsFlagged) {
  const Margins m = margins(Tf::fromCoefficients({100}, {1, 6, 11, 6}));
  EXPECT_FALSE(m.closedLoopStable);
  ASSERT_TRUE(m.gainMargin);
  EXPECT_NEAR(*m.gainMargin, 0.6, 1e-9);  // 60/100
  EXPECT_LT(*m.phaseMargin, 0);
}

TEST(LtiBode, FirstOrderCornerIsMinusThreeDb) {
  const auto b = bode(Tf::fromCoefficients({1}, {1, 1}), {0.001, 1.0, 1000.0});
  EXPECT_NEAR(b.magnitudeDb[1], -10 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(b.phaseDeg[1], -45, 1e-12);
  EXPECT_NEAR(b.phaseDeg[2], -90, 0.1);
  // Unwrapping keeps a third-order lag's phase past -180: 1/(s + 1)^3 has -3 atan(w).
  const auto c = bode(Tf::fromCoefficients({1}, {1, 3, 3, 1}));
  EXPECT_NEAR(c.phaseDeg.back(), -3 * std::atan(c.w.back()) * 180 / 3.14159265358979323846, 1e-9);
}

}  // namespace
}  // namespace lti
}  // namespace lazo
