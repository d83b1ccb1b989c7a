// The state-feedback designs against the targets the firmware's tests will assert,
// each settling time measured against its own time-optimal bound (host/control/time_optimal),
// on the UNO's converters and 720-us actuation delay.
#include "host/control/state_feedback_design.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "host/plant/rc_ladder.hpp"

namespace {

using namespace lazo::control;
using lazo::plant::RcLadder;

ExperimentResult run(const StateFeedbackDesign& d, const RcLadder& plant, double noise = 0,
                     uint64_t seed = 1) {
  ExperimentOptions o = ExperimentOptions::uno(noise);
  o.seed = seed;
  ExperimentResult r = runExperiment(d, plant.model(), o);
  BoundTable bounds(plant.model());
  attachBounds(r, bounds);
  return r;
}

const StateFeedbackDesign& nominalDesign() {
  static const StateFeedbackDesign d =
      designStateFeedback(RcLadder().model(), defaultLadderWeights());
  return d;
}

TEST(StateFeedbackDesign, LadderWeights) {
  // v = (noise^2 + 1/12) LSB^2 / conversions, LSB = 5/1024 V.
  const auto w = ladderWeights(1, 2, 3, 4, 5, 2, 4);
  EXPECT_NEAR(w.v, (4 + 1.0 / 12) * std::pow(5.0 / 1024, 2) / 4, 1e-18);
  EXPECT_EQ(w.q, Eigen::Vector2d(1, 2));
  EXPECT_EQ(w.w, Eigen::Vector3d(3, 4, 5));
  EXPECT_EQ(w.r, 1);
}

TEST(StateFeedbackDesign, NominalSquareWaveTargets) {
  // Targets: steady high edge <= 2.95 s, low <= 3.75 s, overshoot < 1 % of the step, steady
  // error <= 2 ADC counts. reference-numbers.md's robust LQR reached 2.69 / 3.44 s.
  const auto r = run(nominalDesign(), RcLadder());
  const auto s = summarise(r);
  ASSERT_TRUE(s.high && s.low && s.allSettled);
  EXPECT_LE(*s.high->settling, 2.95);
  EXPECT_LE(*s.low->settling, 3.75);
  EXPECT_LT(s.maxOvershootPercent, 1.0);
  EXPECT_LE(s.maxSteadyErrorCounts, 2.0);
  for (const auto& e : r.edges) {
    // No law beats the bound (on its own 10-ms grid; the 720-us delay shifts the hold grid by
    // less than one check step).
    EXPECT_GE(*e.settlingDense, *e.bound - 0.0101) << e.time;
  }
}

TEST(StateFeedbackDesign, EveryCornerWithinTenPercentOfItsBound) {
  // Targets: at the 16 corners of +-20 % parts, the nominal design: each edge within 1.10x of
  // that corner's own bound, overshoot < 2 %, steady error <= 2.5 counts (2 until issue 25: the
  // disturbance estimate, now with a 6.9-s time constant, still carries a corner's model error
  // into the last second of a 6-s edge: 2.3 counts at worst).
  for (const auto& corner : toleranceCorners(RcLadder(), 0.2)) {
    const auto r = run(nominalDesign(), corner);
    for (const auto& e : r.edges) {
      ASSERT_TRUE(e.ratio()) << corner.r1 << " " << e.time;
      EXPECT_LE(*e.ratio(), 1.10) << "R1 " << corner.r1 << " C2 " << corner.c2 << " t " << e.time;
      EXPECT_LT(e.overshootPercent, 2.0);
      EXPECT_LE(std::fabs(e.steadyErrorCounts), 2.5);
    }
  }
}

TEST(StateFeedbackDesign, TwoLsbNoiseStillWithinTenPercent) {
  // Target: with 2 LSB rms of ADC noise still within 1.10x (the nominal plant, three noise
  // sequences).
  for (uint64_t seed : {1, 2, 3}) {
    const auto r = run(nominalDesign(), RcLadder(), 2.0, seed);
    for (const auto& e : r.edges) {
      ASSERT_TRUE(e.ratio()) << seed << " " << e.time;
      EXPECT_LE(*e.ratio(), 1.10) << "seed " << seed << " t " << e.time;
    }
    EXPECT_LT(summarise(r).maxOvershootPercent, 1.0);
  }
}

TEST(StateFeedbackDesign, AnotherLadderWithinFifteenPercent) {
  // Target: a design for a different ladder within 1.15x of that ladder's bound; the same
  // weights, the model of R1 = 4.7 k, C1 = 220 uF, R2 = 10 k, C2 = 100 uF.
  const RcLadder other{4700, 10000, 220e-6, 100e-6};
  const auto d = designStateFeedback(other.model(), defaultLadderWeights());
  const auto r = run(d, other);
  for (const auto& e : r.edges) {
    ASSERT_TRUE(e.ratio()) << e.time;
    EXPECT_LE(*e.ratio(), 1.15) << e.time;
  }
  EXPECT_LT(summarise(r).maxOvershootPercent, 1.0);
}

TEST(StateFeedbackDesign, NoiseGainsAgreeWithTheImpulseResponse) {
  // Independent: the rms gains as the root of the summed squares of the loop's impulse response
  // from the noise to y and to u, simulated sample by sample with the law itself.
  // The linear loop: no limit, so that the law's hold of d at a limit never acts.
  StateFeedbackDesign d = nominalDesign();
  d.uMin = -1e9;
  d.uMax = 1e9;
  const NoiseGains g = noiseGains(d);
  StateFeedbackLaw law(d);
  law.initialise(0, 0);
  Eigen::Vector2d x(0, 0);
  double sy = 0, su = 0;
  for (int k = 0; k < 200000; ++k) {
    const double y = d.c.dot(x);
    sy += y * y;
    const double u = law.output(0, y + (k == 0 ? 1.0 : 0.0));  // unit noise impulse at k = 0
    su += u * u;
    law.update(u);
    x = d.a * x + d.b * u;
  }
  EXPECT_NEAR(g.output, std::sqrt(sy), 1e-6 * std::sqrt(sy));
  EXPECT_NEAR(g.input, std::sqrt(su), 1e-6 * std::sqrt(su));
}

TEST(StateFeedbackDesign, RobustTuningIsDeterministicAndConsistent) {
  // A short search (the full one takes ~30 s): its reported evaluation equal to a fresh one (the
  // search has no other source of randomness than the seeded noise), and sensible.
  RobustTuningOptions o;
  o.experiment.noiseLsb = 0;
  o.inputGainError = 0;
  o.stressNoiseLsb = 0;
  o.maxEvaluations = 60;
  const auto a = tuneRobust(RcLadder(), o);
  const RobustEvaluator evaluator(RcLadder(), o);
  EXPECT_EQ(evaluator.evaluate(a.design).objective, a.evaluation.objective);
  EXPECT_EQ(a.evaluation.plants.size(), 17u);
  EXPECT_LE(a.evaluations, 60);
  EXPECT_LT(a.evaluation.worstRatio, 1.5);
}

}  // namespace
