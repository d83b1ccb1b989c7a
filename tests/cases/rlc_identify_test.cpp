// Seed 000, items 2 and 3 on a synthetic log of the seed's identified circuit (R = 282.3 Ohm,
// L = 29.4 mH, C = 2.177 uF: the truth that generated the data; the seed's own data are absent).
#include <gtest/gtest.h>

#include <cmath>

#include "host/cases/rlc.hpp"
#include "host/identify/chen.hpp"
#include "host/identify/rlc_parameters.hpp"
#include "host/identify/step_log.hpp"

namespace lazo {
namespace cases {
namespace {

struct Identified {
  identify::ChenFit fit;
  identify::CapacitanceEstimate capacitance;
  identify::RlcParameters rlc;
  identify::CurrentCheck check;
};

Identified identifyRlc(const RlcStepLogOptions& o, std::size_t smoothing = 1) {
  const SeriesRlc truth = SeriesRlc::seedIdentified();
  const telemetry::Table table = rlcStepLog(truth, o);
  const auto log = identify::stepLogFromTable(table, "t", "ve", "vc");
  const auto steps = identify::findSteps(log.t, log.u, log.y);
  EXPECT_GE(steps.size(), 2u);
  identify::ChenOptions co;
  co.smoothing = smoothing;
  Identified r;
  r.fit = identify::fitChen(log.t, log.y, steps[0], co);
  const auto& i = table.column("i");
  const auto cap =
      identify::capacitanceFromStep(log.t, log.y, i, steps[0].onset, steps[0].end, smoothing);
  r.capacitance = cap;
  r.rlc = identify::rlcFromDenominator(r.fit.estimate.tau1, r.fit.estimate.tau2, cap.c);
  r.check = identify::checkCurrent(log.t, log.y, i, cap.c, steps[1].onset, steps[1].end, smoothing);
  return r;
}

// Noise-free: R, L, C within 1 % of the truth; T3 ~ 0 (vC/ve has no zero); item 3's current
// check within 1 % of the peak current.
TEST(RlcIdentification, RecoversTheCircuit) {
  const Identified r = identifyRlc(RlcStepLogOptions());
  const SeriesRlc truth = SeriesRlc::seedIdentified();
  EXPECT_NEAR(r.rlc.c, truth.c, 0.01 * truth.c);
  EXPECT_NEAR(r.rlc.r, truth.r, 0.01 * truth.r);
  EXPECT_NEAR(r.rlc.l, truth.l, 0.01 * truth.l);
  EXPECT_NEAR(r.fit.k, 1.0, 1e-3);
  EXPECT_LT(std::abs(r.fit.estimate.tau3), 0.02 * r.fit.estimate.tau1);
  EXPECT_LT(r.check.rmsRelative, 0.01);
  EXPECT_NEAR(r.check.peakEstimated, r.check.peakMeasured, 0.01 * r.check.peakMeasured);
}

// With measurement noise (10 mV on the voltages, 0.1 mA on the current, seeded): R, L, C within
// 5 %. Backward differences amplify the voltage noise; the median over the steep part of the
// step keeps C usable, as in the seed.
TEST(RlcIdentification, RecoversTheCircuitWithNoise) {
  RlcStepLogOptions o;
  o.noiseVoltage = 0.01;
  o.noiseCurrent = 1e-4;
  o.seed = 7;
  const Identified r = identifyRlc(o, 5);
  const SeriesRlc truth = SeriesRlc::seedIdentified();
  EXPECT_NEAR(r.rlc.c, truth.c, 0.05 * truth.c);
  EXPECT_NEAR(r.rlc.r, truth.r, 0.05 * truth.r);
  EXPECT_NEAR(r.rlc.l, truth.l, 0.05 * truth.l);
}

// More noise (50 mV, 0.5 mA): raw backward differences make C meaningless, and both verdicts say
// so (spread above 50 %, check above 10 % of the peak); smoothing over 25 samples (125 us, a
// twentieth of the step's slow time constant) brings C within 3 % of the truth and the check
// within 10 % again. Reference: the circuit that generated the log.
TEST(RlcIdentification, NoisyLogsAreFlaggedAndSmoothingRepairsThem) {
  RlcStepLogOptions o;
  o.noiseVoltage = 0.05;
  o.noiseCurrent = 5e-4;
  const SeriesRlc truth = SeriesRlc::seedIdentified();
  const Identified raw = identifyRlc(o, 1);
  EXPECT_GT(raw.capacitance.spread, identify::kMaxCapacitanceSpread);
  EXPECT_GT(raw.check.rmsRelative, identify::kMaxCurrentCheckRms);
  const Identified smooth = identifyRlc(o, 25);
  EXPECT_LE(smooth.capacitance.spread, identify::kMaxCapacitanceSpread);
  EXPECT_NEAR(smooth.rlc.c, truth.c, 0.03 * truth.c);
  EXPECT_LE(smooth.check.rmsRelative, identify::kMaxCurrentCheckRms);
}

// Item 1's circuit is underdamped (zeta = 0.23): Chen's method must refuse it, not return
// nonsense.
TEST(RlcIdentification, UnderdampedCircuitIsRefused) {
  const telemetry::Table table = rlcStepLog(SeriesRlc(), RlcStepLogOptions());
  const auto log = identify::stepLogFromTable(table, "t", "ve", "vc");
  const auto steps = identify::findSteps(log.t, log.u, log.y);
  EXPECT_THROW(identify::fitChen(log.t, log.y, steps[0]), std::invalid_argument);
}

}  // namespace
}  // namespace cases
}  // namespace lazo
