// The RC ladder of seed 001 identified from its own simulated open-loop step: Chen's poles within
// 2 % of the poles of H(s) = 1/(R1R2C1C2 s^2 + (R1C1 + R1C2 + R2C2) s + 1) (closed formula from
// the component values, reference-numbers.md: -0.40633, -2.80031).
#include <gtest/gtest.h>

#include <cmath>

#include "host/identify/chen.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace identify {
namespace {

struct Poles {
  double slow, fast;
};

Poles truePoles(const plant::RcLadder& l) {
  const Eigen::Vector3d d = l.denominator();
  const double disc = std::sqrt(d(1) * d(1) - 4 * d(0));
  return {(-d(1) + disc) / (2 * d(0)), (-d(1) - disc) / (2 * d(0))};
}

// quantum > 0 rounds y as lazo's telemetry does (two decimals: 0.01 V).
ChenFit identifyLadder(double amplitude, double dt, double quantum) {
  plant::RcLadder ladder;
  plant::PlantSimulator sim(ladder.model());
  std::vector<double> t, u, y;
  for (int k = 0; k * dt <= 40; ++k) {
    const double tk = k * dt;
    const double uk = tk >= 1 ? amplitude : 0;
    t.push_back(tk);
    u.push_back(uk);
    y.push_back(quantum > 0 ? quantum * std::round(sim.output() / quantum) : sim.output());
    sim.advance(dt, uk);
  }
  const auto steps = findSteps(t, u, y);
  EXPECT_EQ(steps.size(), 1u);
  ChenOptions o;
  return fitChen(t, y, steps.front(), o);
}

TEST(LadderIdentification, ReferenceNumbers) {
  const Poles p = truePoles(plant::RcLadder());
  EXPECT_NEAR(p.slow, -0.40633, 5e-5);
  EXPECT_NEAR(p.fast, -2.80031, 5e-5);
}

TEST(LadderIdentification, ExactStepRecoversPolesWithin2Percent) {
  const Poles p = truePoles(plant::RcLadder());
  const ChenFit f = identifyLadder(1.0, 0.05, 0);
  EXPECT_NEAR(-1 / f.estimate.tau1, p.slow, 0.02 * std::abs(p.slow));
  EXPECT_NEAR(-1 / f.estimate.tau2, p.fast, 0.02 * std::abs(p.fast));
  EXPECT_NEAR(f.k, 1.0, 0.005);
  EXPECT_NEAR(f.estimate.tau3, 0, 0.02);  // H(s) has no zero
}

// A 0 -> 3.5 V step logged with lazo's two decimals (0.01 V) at the control period 0.1 s: the
// slow pole still within 2 %, the fast one (which the rounding blurs most: the step is nearly
// first order at 7:1) within 3 %.
TEST(LadderIdentification, TelemetryResolutionStep) {
  const Poles p = truePoles(plant::RcLadder());
  const ChenFit f = identifyLadder(3.5, 0.1, 0.01);
  EXPECT_NEAR(-1 / f.estimate.tau1, p.slow, 0.02 * std::abs(p.slow));
  EXPECT_NEAR(-1 / f.estimate.tau2, p.fast, 0.03 * std::abs(p.fast));
}

}  // namespace
}  // namespace identify
}  // namespace lazo
