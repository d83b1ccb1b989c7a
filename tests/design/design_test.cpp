// PI design against the seed's numbers (001) and reference-numbers.md (checked values), closed
// forms for the cancellation design, and the conflict analysis.
#include "host/design/pi_design.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "host/design/monte_carlo.hpp"
#include "host/plant/plant_file.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace design {
namespace {

lti::TransferFunction seedPlant() {
  return ladderTransferFunction(plant::RcLadder());
}

// One design shared by the tests (about a second to compute).
const Design& seedDesign() {
  static const Design d = designPi(seedPlant(), Specs());
  return d;
}

TEST(DesignSpecs, SeedBoundaries) {
  // Seed 001 Apendice B: sigma = 0.8, zeta > 0.6901, angle 46.3619 deg.
  EXPECT_DOUBLE_EQ(sigmaForSettling(5), 0.8);
  EXPECT_NEAR(dampingForOvershoot(0.05), 0.6901, 5e-5);
  EXPECT_NEAR(dampingAngleDeg(dampingForOvershoot(0.05)), 46.3619, 5e-4);
  Specs bad;
  bad.settlingTime = -1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(DesignPi, CancelsTheSlowPoleOfTheComponents) {
  // reference-numbers.md (checked): poles -0.40633, -2.80031.
  const Design& d = seedDesign();
  EXPECT_NEAR(d.cancelledPole, -0.40633, 5e-6);
  EXPECT_NEAR(d.controller.zero, 0.40633, 5e-6);
  // ZOH of K (s + a)/s: z0 = 1 - a Ts; the seed's C(z) zero is 0.9594 (001 eq. 6).
  EXPECT_NEAR(d.constants.zero, 1 - d.controller.zero * 0.1, 1e-12);
  EXPECT_NEAR(d.constants.zero, 0.9594, 5e-5);
  EXPECT_NEAR(d.constants.g0, d.controller.gain, 1e-12);
  EXPECT_NEAR(d.constants.g1, -d.controller.gain * d.constants.zero, 1e-12);
}

TEST(DesignPi, ChoosesAGainOfAboutOnePointSix) {
  // The seed chose K = 1.5996 in Sisotool; lazo's own pick in the gain range may differ a little.
  const Design& d = seedDesign();
  ASSERT_TRUE(d.feasibleSpecs);
  EXPECT_NEAR(d.controller.gain, 1.6, 0.03);
  EXPECT_TRUE(d.continuous.meetsAll());
  EXPECT_TRUE(d.discrete.meetsAll());
}

TEST(DesignPi, RangeEdgesFollowClosedForms) {
  // After cancellation L = (K/a2) / (s (s + p2)) and the loop is s^2 + p2 s + K/a2: the poles are
  // real up to K = a2 p2^2 / 4 (critical damping), the upper end of the over-damped range.
  const Design& d = seedDesign();
  const plant::RcLadder rc;
  const auto den = rc.denominator();
  const double a2 = den(0);
  const double p2 = den(1) / a2 - d.controller.zero;  // sum of the plant's poles
  ASSERT_EQ(d.feasibleOverdamped.size(), 1u);
  EXPECT_NEAR(d.feasibleOverdamped[0].hi, a2 * p2 * p2 / 4, 1e-6);
  // The lower end is where the 2 % settling reaches 5 s: just inside meets it, just outside not.
  const double lo = d.feasible.front().lo;
  EvaluationOptions ev;
  const Specs specs;
  EXPECT_TRUE(evaluate(seedPlant(), {lo * 1.001, d.controller.zero}, specs, Domain::kContinuous, ev)
                  .meets[static_cast<size_t>(Spec::kSettling)]);
  EXPECT_FALSE(
      evaluate(seedPlant(), {lo * 0.999, d.controller.zero}, specs, Domain::kContinuous, ev)
          .meets[static_cast<size_t>(Spec::kSettling)]);
  // Closed-loop poles at the chosen gain: roots of s^2 + p2 s + K/a2 (and the cancelled -a).
  const double k = d.controller.gain / a2;
  const double r1 = (-p2 + std::sqrt(p2 * p2 - 4 * k)) / 2,
               r2 = (-p2 - std::sqrt(p2 * p2 - 4 * k)) / 2;
  int matched = 0;
  for (const auto& p : d.continuous.closedLoopPoles) {
    if (std::abs(p - r1) < 1e-7 || std::abs(p - r2) < 1e-7) ++matched;
  }
  EXPECT_EQ(matched, 2);
}

TEST(DesignPi, SeedControllerReproducesTheSeedsNumbers) {
  // C(s) = 1.5996 (s + 0.4060)/s on the component-value plant. reference-numbers.md, checked:
  // settling 4.65 s, peak control 1.6909 V, PM 77.27 deg at 0.634 rad/s, GM infinite
  // (seed: 4.64 s, 1.6906 V, 77.2 deg, inf).
  const EvaluationOptions ev;
  const Specs specs;
  const LoopMetrics c =
      evaluate(seedPlant(), PiController{1.5996, 0.4060}, specs, Domain::kContinuous, ev);
  ASSERT_TRUE(c.settlingFinalValueBand && c.margins.phaseMargin);
  EXPECT_NEAR(*c.settlingFinalValueBand, 4.65, 0.005);
  EXPECT_NEAR(c.peakControl, 1.6909, 1e-4);
  EXPECT_NEAR(c.peakControl, 1.6906, 5e-4);
  EXPECT_NEAR(*c.margins.phaseMargin, 77.27, 0.005);
  EXPECT_NEAR(*c.margins.phaseMargin, 77.2, 0.1);
  EXPECT_NEAR(*c.margins.gainCrossover, 0.634, 5e-4);
  EXPECT_FALSE(c.margins.gainMargin);
  EXPECT_NEAR(c.overshootPercentStepinfo, 0, 1e-6);

  // C(z) = 1.5996 (z - 0.9594)/(z - 1) at 0.1 s, exact ZOH plant, u in [0, 5] V (checked:
  // 4.28 s, 0.13 %, 1.6935 V; seed's Simulink 4.40 s, 0.0659 %, 1.6936 V).
  const auto cz = lti::TransferFunction::fromCoefficients({1.5996, -1.5996 * 0.9594}, {1, -1}, 0.1);
  const LoopMetrics z = evaluateDiscrete(seedPlant(), cz, specs, ev);
  ASSERT_TRUE(z.settlingFinalValueBand);
  EXPECT_NEAR(*z.settlingFinalValueBand, 4.28, 0.005);
  EXPECT_NEAR(z.overshootPercentStepinfo, 0.13, 0.005);
  EXPECT_NEAR(z.peakControl, 1.6935, 1e-4);
  EXPECT_NEAR(z.peakControl, 1.6936, 2e-4);
}

TEST(DesignPi, SeedGainWithExactCancellationGivesTheSeedsSettling) {
  // With the zero on the pole of the components, K = 1.5996 settles in the seed's 4.64 s with a
  // peak control of 1.69 V (seed 001, section V-A).
  Design d;
  DesignOptions o;
  o.gain = 1.5996;
  d = designPi(seedPlant(), Specs(), o);
  ASSERT_TRUE(d.continuous.settlingFinalValueBand);
  EXPECT_NEAR(*d.continuous.settlingFinalValueBand, 4.64, 0.005);
  EXPECT_NEAR(d.continuous.peakControl, 1.69, 0.005);
  EXPECT_EQ(d.reason, "given (--gain)");
}

TEST(DesignPi, UnmeetableSettlingSaysByHowMuch) {
  // Cancellation leaves s^2 + p2 s + K/a2: the real part never goes below -p2/2 = -1.4, so a
  // 1 s settling is out of reach for any K.
  Specs s;
  s.settlingTime = 1;
  const Design d = designPi(seedPlant(), s);
  EXPECT_FALSE(d.feasibleSpecs);
  ASSERT_FALSE(d.conflicts.empty());
  bool named = false;
  for (const auto& c : d.conflicts) {
    if (c.find("settling") != std::string::npos && c.find("short by") != std::string::npos)
      named = true;
  }
  EXPECT_TRUE(named) << d.conflicts.front();
}

TEST(DesignPi, OvershootOfAFastSpecIsTheLoopsOwn) {
  // A settling spec far below the plant's reach (0.1 s) once cut the step's window at 2 s, before
  // the loop had settled, and took the last sample for yf: K = 4.73 printed 1.57 % "ok". After
  // cancellation the loop is (K/a2) / (s^2 + p2 s + K/a2), no zero: its overshoot is
  // exp(-zeta pi / sqrt(1 - zeta^2)), with wn^2 = K/a2 and 2 zeta wn = p2 (closed form, 1e-3 %).
  Specs s;
  s.settlingTime = 0.1;
  const double zero = seedDesign().controller.zero;
  const auto den = plant::RcLadder().denominator();
  const double a2 = den(0), p2 = den(1) / a2 - zero;
  for (const double k : {2.0, 4.7315}) {
    const LoopMetrics m =
        evaluate(seedPlant(), {k, zero}, s, Domain::kContinuous, EvaluationOptions());
    const double wn = std::sqrt(k / a2), zeta = p2 / (2 * wn);
    const double expected = 100 * std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(m.overshootPercentStepinfo, expected, 1e-3) << "K = " << k;
    EXPECT_EQ(m.meets[static_cast<int>(Spec::kOvershoot)], expected < 100 * s.overshoot);
  }
}

TEST(DesignPi, PeakControlAgainstSettlingConflict) {
  // u(0+) = K for a unit step, and settling needs K >= 1.5155: a 1.2 V limit cannot hold.
  Specs s;
  s.peakControl = 1.2;
  const Design d = designPi(seedPlant(), s);
  EXPECT_FALSE(d.feasibleSpecs);
  bool pair = false;
  for (const auto& c : d.conflicts) {
    if (c.find("peak control") != std::string::npos && c.find("settling") != std::string::npos) {
      pair = true;
    }
  }
  EXPECT_TRUE(pair);
  // With a generous limit the range's top is where the peak control reaches it (linear in K).
  s.peakControl = 1.7;
  const Design ok = designPi(seedPlant(), s);
  ASSERT_TRUE(ok.feasibleSpecs);
  EXPECT_NEAR(evaluate(seedPlant(), {ok.continuousScan.perSpec[5].front().hi, ok.controller.zero},
                       s, Domain::kContinuous, EvaluationOptions())
                  .peakControl,
              1.7, 1e-5);
}

TEST(DesignPi, BadInput) {
  EvaluationOptions ev;
  DesignOptions o;
  o.evaluation.ts = 0;
  EXPECT_THROW(designPi(seedPlant(), Specs(), o), std::invalid_argument);
  o.evaluation.ts = -0.1;
  EXPECT_THROW(designPi(seedPlant(), Specs(), o), std::invalid_argument);
  // Complex slowest pole, integrator, unstable pole: nothing the method can cancel.
  EXPECT_THROW(slowPole(lti::TransferFunction::fromCoefficients({1}, {1, 0.2, 1})),
               std::invalid_argument);
  EXPECT_THROW(slowPole(lti::TransferFunction::fromCoefficients({1}, {1, 1, 0})),
               std::invalid_argument);
  EXPECT_THROW(slowPole(lti::TransferFunction::fromCoefficients({1}, {1, -1})),
               std::invalid_argument);
  EXPECT_THROW(designPi(lti::TransferFunction::fromCoefficients({1}, {1, 1}, 0.1), Specs()),
               std::invalid_argument);
}

// A model's ladder has the model's denominator (closed form: R1 R2 C1 C2 and R1 C1 + R1 C2 +
// R2 C2), with equal stage time constants; the model's gain and zero are reported, not kept.
TEST(EquivalentLadder, HasTheModelsPolesAndSaysWhatItLeavesOut) {
  const plant::RcLadder seed;
  const Eigen::Vector3d den = seed.denominator();
  const plant::EquivalentLadder e =
      plant::equivalentLadder({{2 * 0.99 * 0.02, 2 * 0.99}, {2 * den(0), 2 * den(1), 2.0}});
  const Eigen::Vector3d got = e.ladder.denominator();
  EXPECT_NEAR(got(0), den(0), 1e-12 * den(0));
  EXPECT_NEAR(got(1), den(1), 1e-12 * den(1));
  EXPECT_NEAR(e.ladder.r1 * e.ladder.c1, e.ladder.r2 * e.ladder.c2, 1e-12);
  EXPECT_EQ(e.ladder.r1, 10e3);
  EXPECT_NEAR(e.gain, 0.99, 1e-12);
  EXPECT_NEAR(e.t3, 0.02, 1e-12);
  EXPECT_NE(e.describe().find("gain 0.99 and zero at -50 1/s"), std::string::npos) << e.describe();
  // The seed's ladder is close to equal stages (0.941 and 0.934 s): so is its equivalent.
  EXPECT_NEAR(e.ladder.c1, seed.c1, 0.01 * seed.c1);
  EXPECT_NEAR(e.ladder.r2 * e.ladder.c2, seed.r2 * seed.c2, 0.01 * seed.r2 * seed.c2);
  EXPECT_EQ(plant::equivalentLadder({{2}, {1, 3, 2}}).describe().find("left out"),
            std::string::npos);
  for (const plant::PlantModel& bad : std::vector<plant::PlantModel>{
           {{1}, {1, 0.2, 1}},     // complex poles
           {{1}, {1, 2, 1}},       // a double pole
           {{1}, {1, -3, 2}},      // unstable
           {{1}, {1, 3, 0}},       // a pole at 0
           {{1}, {1, 3, 3, 1}},    // third order
           {{1, 2, 3}, {1, 3, 2}}  // two zeros
       }) {
    EXPECT_THROW(plant::equivalentLadder(bad), std::invalid_argument);
  }
}

TEST(DesignMonteCarlo, DeterministicAndBounded) {
  const Design& d = seedDesign();
  MonteCarloOptions o;
  o.tolerance = 0.05;
  o.samples = 40;
  o.threads = 1;
  const auto one = monteCarlo(plant::RcLadder(), d, o);
  o.threads = 2;
  const auto two = monteCarlo(plant::RcLadder(), d, o);
  EXPECT_EQ(one.allBoth, two.allBoth);
  EXPECT_EQ(one.settlingDiscrete.median, two.settlingDiscrete.median);
  for (size_t i = 0; i < 40; ++i) {
    const auto p = perturbedLadder(plant::RcLadder(), o, i);
    EXPECT_LE(std::fabs(p.r1 / 9960 - 1), 0.05 + 1e-12);
    EXPECT_LE(std::fabs(p.c2 / 94.7e-6 - 1), 0.05 + 1e-12);
  }
  // A tiny tolerance keeps every plant inside the specs the nominal one meets with margin.
  o.tolerance = 1e-4;
  EXPECT_EQ(monteCarlo(plant::RcLadder(), d, o).allBoth, 40u);
  // 40 % makes plants slow enough to miss the 5 s settling.
  o.tolerance = 0.4;
  EXPECT_LT(monteCarlo(plant::RcLadder(), d, o).allBoth, 40u);
  o.tolerance = 0;
  EXPECT_THROW(monteCarlo(plant::RcLadder(), d, o), std::invalid_argument);
}

}  // namespace
}  // namespace design
}  // namespace lazo
