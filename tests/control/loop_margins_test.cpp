// The sampled loop's margins (host/control/loop_margins.hpp) against two independent
// computations: lti::margins on the loop's transfer function (polynomials, the PI's path in
// `lazo design`) for a loop without actuation delay, and the figures issue 25 measured on the
// image's state feedback with the 1.032-ms delay by its own frequency sweep.
#include <gtest/gtest.h>

#include "firmware/core/board.hpp"
#include "host/control/loop_margins.hpp"
#include "host/control/state_feedback_design.hpp"
#include "host/lti/conversions.hpp"
#include "host/lti/discretize.hpp"
#include "host/lti/frequency_response.hpp"
#include "host/plant/rc_ladder.hpp"

namespace {

using namespace lazo;
using namespace lazo::control;

constexpr double kTs = 0.1;
const double kDelay = board::kActuationDelayUs * 1e-6;

TEST(LoopMargins, ThePiWithoutDelayAgreesWithTheTransferFunctionsMargins) {
  const plant::RcLadder ladder;
  const double k = 1.5996, z0 = 0.9594;
  const LoopMargins m = loopMargins(ladder.model(), kTs, 0.0, piController(k, z0));
  // L(z) = K (z - z0)/(z - 1) P(z), P the ZOH transfer function of the ladder.
  const lti::TransferFunction p =
      lti::c2d(lti::toTransferFunction(ladder.model()), kTs, lti::Discretization::kZoh);
  const auto c = lti::TransferFunction::fromCoefficients({k, -k * z0}, {1.0, -1.0}, kTs);
  const lti::Margins ref = lti::margins(lti::series(c, p));
  ASSERT_TRUE(m.stable);
  ASSERT_TRUE(m.phaseMarginDeg && ref.phaseMargin);
  EXPECT_NEAR(*m.phaseMarginDeg, *ref.phaseMargin, 0.01);
  EXPECT_NEAR(m.gainCrossover, *ref.gainCrossover, 1e-4);
  ASSERT_TRUE(m.gainMarginDb && ref.gainMarginDb);
  EXPECT_NEAR(*m.gainMarginDb, *ref.gainMarginDb, 0.01);
  ASSERT_TRUE(m.delayMarginS && ref.delayMargin);
  EXPECT_NEAR(*m.delayMarginS, *ref.delayMargin, 1e-3);
  // The PI's gain from y to u at Nyquist: K (1 + z0) / 2.
  EXPECT_NEAR(m.noiseGain, k * (1 + z0) / 2, 1e-9);
}

TEST(LoopMargins, TheImagesStateFeedbackWithItsActuationDelay) {
  const plant::RcLadder ladder;
  const StateFeedbackDesign d = designStateFeedback(ladder.model(), defaultLadderWeights());
  const RobustMargins r = robustMargins(ladder, 0.2, kTs, kDelay, stateFeedbackController(d));
  // The image's design since issue 25's integral action (W_d 0.04 V^2, the estimate's time
  // constant 2.4 s): 73.2 deg, 14.7 dB, 350 ms nominal; 57.2 deg, 8.08 dB, 122 ms at the worst
  // corner; about 70 V/V from y to u at high frequency (the 45-min estimate of before: 81.5 deg,
  // 15.5 dB, 421 ms; 63.6 deg, 8.8 dB, 145 ms, issue 25's own sweep; lti::margins checks the
  // method above). Tolerance: their last digit.
  ASSERT_TRUE(r.allStable);
  EXPECT_NEAR(*r.nominal.phaseMarginDeg, 73.2, 0.06);
  EXPECT_NEAR(*r.nominal.gainMarginDb, 14.7, 0.06);
  EXPECT_NEAR(*r.nominal.delayMarginS, 0.350, 0.0006);
  EXPECT_NEAR(*r.worst.phaseMarginDeg, 57.2, 0.06);
  EXPECT_NEAR(*r.worst.gainMarginDb, 8.08, 0.006);
  EXPECT_NEAR(*r.worst.delayMarginS, 0.122, 0.0006);
  EXPECT_NEAR(r.nominal.noiseGain, 70, 1);
  // 1.22 samples of delay at the worst corner: below the house's 2, and said so.
  EXPECT_TRUE(marginShortfalls(r.nominal, kTs).empty());
  const auto s = marginShortfalls(r.worst, kTs);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0], "delay margin 122 ms < 2 samples (200 ms)");
}

TEST(LoopMargins, ShortfallsAreNamed) {
  LoopMargins m;
  m.phaseMarginDeg = 38.24;
  m.gainMarginDb = 5.0;
  m.delayMarginS = 0.15;
  m.stable = true;
  const auto s = marginShortfalls(m, kTs);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], "phase margin 38.2 deg < 45 deg");
  EXPECT_EQ(s[1], "gain margin 5.0 dB < 6 dB");
  EXPECT_EQ(s[2], "delay margin 150 ms < 2 samples (200 ms)");
}

}  // namespace
