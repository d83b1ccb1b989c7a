// The closed-loop experiment: the harness against the seed's PI numbers of
// reference-numbers.md, the UNO's converters, determinism, and the 720-us actuation delay.
#include "host/control/experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "firmware/core/state_feedback.hpp"
#include "host/control/state_feedback_design.hpp"
#include "host/lti/conversions.hpp"
#include "host/lti/discretize.hpp"
#include "host/lti/simulation.hpp"
#include "host/plant/rc_ladder.hpp"

namespace {

using namespace lazo::control;
using lazo::plant::RcLadder;

TEST(Experiment, SeedPiReproducesTheCheckedSquareWave) {
  // reference-numbers.md, "Square-wave reference", checked (exact ZOH, windup), K = 1.5996,
  // z = 0.9594: high edge final 3.4987 V and 2 % settling 4.09 s; low edge 0.9405 V after 6 s,
  // never within 2 % in 6 s, 6.13 % of 1 V below it. Ideal converters, no delay, as checked
  // there; steady edges (the windup still fades in the first period). Final values at the
  // instant of the next edge ("after 6 s"), settling on the 10-ms grid (the checked value is
  // interpolated).
  PiLaw pi(1.5996, 0.9594, 0, 5);
  ExperimentOptions o;
  const auto r = runExperiment(pi, RcLadder().model(), o);
  ASSERT_EQ(r.edges.size(), 6u);
  const EdgeMetrics& low = r.edges[3];   // 18 s
  const EdgeMetrics& high = r.edges[4];  // 24 s
  EXPECT_NEAR(r.y[240], 0.9405, 1e-4);   // t = 24 s, 6 s after the low edge
  EXPECT_NEAR(r.y[300], 3.4987, 1e-4);   // t = 30 s, 6 s after the high edge
  ASSERT_TRUE(high.settlingDense);
  EXPECT_NEAR(*high.settlingDense, 4.09, 0.011);
  EXPECT_FALSE(low.settling);
  EXPECT_NEAR(low.overshootPercent * 2.5 / 1.0, 6.13, 0.02);  // % of the step -> % of 1 V
}

TEST(Experiment, APiWithoutLimitsIsTheDiscreteClosedLoopAtTheSamples) {
  // Without limits the sampled plant is exactly its ZOH equivalent, so y(kT) must equal the step
  // response of feedback(C(z) Gzoh(z)) (an independent path: polynomials instead of a time loop).
  using lazo::lti::TransferFunction;
  const TransferFunction plant = TransferFunction::fromCoefficients({1}, {0.87886, 2.81817, 1});
  const double ts = 0.1;
  const TransferFunction cz =
      lazo::lti::c2d(TransferFunction::fromCoefficients({1.6, 1.6 * 0.4063}, {1, 0}), ts);
  const auto closed = lazo::lti::stepResponse(
      lazo::lti::feedback(lazo::lti::series(cz, lazo::lti::c2d(plant, ts))), 8.0);
  const double g0 = cz.num(0) / cz.den(0), g1 = cz.num(1) / cz.den(0);
  PiLaw pi = PiLaw::withTaps(g0, g1, -1e6, 1e6);
  ExperimentOptions o;
  o.duration = 8.1;  // 81 samples, 0 .. 8 s
  o.high = 1;
  o.low = -1;
  o.halfPeriod = 100;  // a step: the reference holds `high`
  o.uMin = -1e6;
  o.uMax = 1e6;
  o.denseSubsteps = 7;
  const auto r = runExperiment(pi, lazo::lti::toStateSpace(plant), o);
  ASSERT_EQ(r.t.size(), 81u);
  ASSERT_GE(closed.t.size(), r.t.size());
  for (size_t k = 0; k < r.t.size(); ++k) {
    EXPECT_NEAR(r.y[k], closed.output()[k], 1e-10) << k;  // 9e-12: the rounding of 567 substeps
    EXPECT_EQ(r.uRequested[k], r.u[k]) << k;              // nothing clamped
  }
  EXPECT_EQ(r.tDense.size(), r.t.size() * 7);
}

TEST(Experiment, APiAsksBeforeTheLimitsAndTheRunClampsIt) {
  // u(0) = g0 e(0) = K x 1 V from rest (the difference equation's first sample); the plant gets
  // the clamped 1 V, the law's own state the same (kClampState).
  PiLaw pi(2.5, 0.9, 0, 1, lazo::core::AntiWindup::kClampState);
  ExperimentOptions o;
  o.duration = 0.55;
  o.high = 1;
  o.low = -1;
  o.halfPeriod = 100;
  o.uMax = 1;
  const auto r = runExperiment(pi, RcLadder().model(), o);
  EXPECT_DOUBLE_EQ(r.uRequested[0], 2.5);
  EXPECT_EQ(r.u[0], 1.0);
  // Next: the state is clamped to 1 V, so u_req(1) = 1 + K e(1) - K z e(0), y(1) from the plant.
  EXPECT_NEAR(r.uRequested[1], 1 + 2.5 * (1 - r.y[1]) - 2.5 * 0.9 * 1.0, 1e-12);
}

TEST(Experiment, UnoConverters) {
  // With a constant request the plant settles on the PWM level nearest to it, and the law sees
  // the ADC's code at its mid-point: checked by a law that asks a fixed 2.0 V.
  struct Fixed : SampledController {
    double seen = 0;
    void initialise(double, double) override {}
    double output(double, double y) override {
      seen = y;
      return 2.0;
    }
    void update(double) override {}
  } law;
  ExperimentOptions o = ExperimentOptions::uno();
  o.duration = 30;
  const auto r = runExperiment(law, RcLadder().model(), o);
  // Nearest level to 2.0 V: 5 (n + 1)/256 with n = 101 is 1.9922 V, n = 102 is 2.0117 V.
  EXPECT_NEAR(r.u.back(), 5.0 * 102 / 256, 1e-12);
  const double y = r.y.back();
  EXPECT_NEAR(law.seen, (std::floor(y * 1024 / 5) + 0.5) * 5 / 1024, 1e-12);
  EXPECT_NEAR(y, 5.0 * 102 / 256, 1e-4);  // at rest after 30 s (the slow pole's e^-12)
}

TEST(Experiment, NoiseIsSeededAndRepeats) {
  const auto d = designStateFeedback(RcLadder().model(), defaultLadderWeights());
  ExperimentOptions o = ExperimentOptions::uno(1);
  const auto a = runExperiment(d, RcLadder().model(), o);
  const auto b = runExperiment(d, RcLadder().model(), o);
  o.seed = 2;
  const auto c = runExperiment(d, RcLadder().model(), o);
  EXPECT_EQ(a.yMeasured, b.yMeasured);
  EXPECT_EQ(a.u, b.u);
  EXPECT_NE(a.yMeasured, c.yMeasured);
}

TEST(Experiment, ActuationDelayOfTheUnoDoesNotMatter) {
  // 720 us of the 100-ms period: the settling times at the samples must not move, the dense
  // ones by at most one 10-ms step, the final values by well under an ADC count.
  const auto d = designStateFeedback(RcLadder().model(), defaultLadderWeights());
  ExperimentOptions with = ExperimentOptions::uno(), without = with;
  without.actuationDelay = 0;
  const auto a = runExperiment(d, RcLadder().model(), with);
  const auto b = runExperiment(d, RcLadder().model(), without);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (size_t i = 0; i < a.edges.size(); ++i) {
    ASSERT_TRUE(a.edges[i].settling && b.edges[i].settling);
    EXPECT_NEAR(*a.edges[i].settling, *b.edges[i].settling, 1e-9) << i;
    EXPECT_NEAR(*a.edges[i].settlingDense, *b.edges[i].settlingDense, 0.0101) << i;
    EXPECT_NEAR(a.edges[i].finalValue, b.edges[i].finalValue, 2e-3) << i;
  }
}

TEST(Experiment, DisturbanceStep) {
  // No disturbance: the loop stays at rest exactly (bumpless start). A design whose disturbance
  // estimate is fast (observer poles well inside the unit circle) removes a 0.05 V input step
  // completely (integral action: zero steady-state error, closed formula); for the default
  // design the peak equals that of the textbook (unsplit) law on the discrete model, run here.
  StateFeedbackWeights fast;
  fast.q = Eigen::Vector2d(0.1, 300);
  fast.w = Eigen::Vector3d(1e-6, 1e-6, 1e-3);
  fast.v = 2.4e-5;
  const auto model = RcLadder().model();
  const auto d = designStateFeedback(model, fast);
  const auto still = disturbanceStep(d, model, 2.0, 0.0, 10);
  EXPECT_LT(still.peakError, 1e-12);
  const auto r = disturbanceStep(d, model, 2.0, 0.05, 60);
  EXPECT_LT(std::fabs(r.finalError), 1e-6);
  ASSERT_TRUE(r.withinOneCount);
  const auto slow = designStateFeedback(model, defaultLadderWeights());
  const auto s = disturbanceStep(slow, model, 2.0, 0.05, 10);
  Eigen::Vector2d x(2, 2);
  Eigen::Vector3d z(2, 2, 0);
  double peak = 0;
  // The law starts from a reference of 0: its first r = 2 V is an edge, and the integral action
  // rests (state_feedback.hpp) while u is at a limit and core::kIntegralRestSamples more.
  int rest = lazo::core::kIntegralRestSamples;
  for (int k = 0; k < 100; ++k) {
    const double y = slow.c.dot(x);
    peak = std::max(peak, std::fabs(y - 2));
    Eigen::Vector3d zc = z + slow.m * (y - slow.ca.dot(z));
    const double u = std::min(5.0, std::max(0.0, slow.kr * 2 - slow.kaug.dot(zc)));
    if (rest > 0) {
      zc(2) = z(2);
      if (u > 0 && u < 5) --rest;
    }
    z = slow.aa * zc + slow.ba * u;
    x = slow.a * x + slow.b * (u + 0.05);
  }
  EXPECT_NEAR(s.peakError, peak, 1e-9);
  EXPECT_GT(s.peakError, 0.0);
}

TEST(Experiment, BadInput) {
  PiLaw pi(1, 0.9, 0, 5);
  ExperimentOptions o;
  o.actuationDelay = 0.2;
  EXPECT_THROW(runExperiment(pi, RcLadder().model(), o), std::invalid_argument);
  o = ExperimentOptions();
  o.high = o.low;
  EXPECT_THROW(runExperiment(pi, RcLadder().model(), o), std::invalid_argument);
  o = ExperimentOptions();
  o.adcAverage = 0;
  EXPECT_THROW(runExperiment(pi, RcLadder().model(), o), std::invalid_argument);
}

}  // namespace
