// The time-optimal bound against the numbers of shared/notes/reference-numbers.md,
// section "Control under the 0..5 V limit", and against an independent computation: the
// continuous one-switch bang-bang law, integrated here with Eigen's matrix exponential.
#include "host/control/time_optimal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "host/plant/rc_ladder.hpp"

namespace {

using lazo::control::minimumSettlingTime;
using lazo::control::TimeOptimalOptions;
using lazo::plant::RcLadder;

// The bisection resolves the 10-ms check grid; the reference numbers are given to 0.01 s.
constexpr double kReferenceTolerance = 0.02;

// Nominal plant of seed 001 (RcLadder's defaults: 9.96 k, 94.5 uF, 9.86 k, 94.7 uF).
TEST(TimeOptimal, ReferenceNumbersNominalPlant) {
  const auto plant = RcLadder().model();
  // reference-numbers.md: 1 -> 3.5 V 2.69 s; 3.5 -> 1 V 3.43 s; 0 -> 3.5 V 3.24 s; 0 -> 1 V 1.01 s.
  EXPECT_NEAR(minimumSettlingTime(plant, 1, 3.5).settlingTime, 2.69, kReferenceTolerance);
  EXPECT_NEAR(minimumSettlingTime(plant, 3.5, 1).settlingTime, 3.43, kReferenceTolerance);
  EXPECT_NEAR(minimumSettlingTime(plant, 0, 3.5).settlingTime, 3.24, kReferenceTolerance);
  EXPECT_NEAR(minimumSettlingTime(plant, 0, 1).settlingTime, 1.01, kReferenceTolerance);
}

TEST(TimeOptimal, ReferenceNumbersSixteenCorners) {
  // reference-numbers.md: over the 16 corners of +-20 % parts rising 1.72-3.87 s, falling
  // 2.19-4.93 s, all parts +20 % slowest.
  const RcLadder n;
  double riseMin = 1e9, riseMax = 0, fallMin = 1e9, fallMax = 0;
  int slowestRise = -1, slowestFall = -1;
  for (int corner = 0; corner < 16; ++corner) {
    const auto f = [&](int bit) { return (corner >> bit) & 1 ? 1.2 : 0.8; };
    const RcLadder rc{n.r1 * f(0), n.r2 * f(1), n.c1 * f(2), n.c2 * f(3)};
    const double rise = minimumSettlingTime(rc.model(), 1, 3.5).settlingTime;
    const double fall = minimumSettlingTime(rc.model(), 3.5, 1).settlingTime;
    riseMin = std::min(riseMin, rise);
    fallMin = std::min(fallMin, fall);
    if (rise > riseMax) riseMax = rise, slowestRise = corner;
    if (fall > fallMax) fallMax = fall, slowestFall = corner;
  }
  EXPECT_NEAR(riseMin, 1.72, kReferenceTolerance);
  EXPECT_NEAR(riseMax, 3.87, kReferenceTolerance);
  EXPECT_NEAR(fallMin, 2.19, kReferenceTolerance);
  EXPECT_NEAR(fallMax, 4.93, kReferenceTolerance);
  EXPECT_EQ(slowestRise, 15);
  EXPECT_EQ(slowestFall, 15);
}

TEST(TimeOptimal, HorizonDoesNotBind) {
  // The terminal equilibrium is stronger than "in the band for ever"; it must not change T.
  const auto plant = RcLadder().model();
  TimeOptimalOptions longer;
  longer.horizon = 15;
  for (const auto& e : {std::pair{1.0, 3.5}, std::pair{3.5, 1.0}}) {
    const auto automatic = minimumSettlingTime(plant, e.first, e.second);
    EXPECT_DOUBLE_EQ(minimumSettlingTime(plant, e.first, e.second, longer).settlingTime,
                     automatic.settlingTime);
  }
}

TEST(TimeOptimal, SolutionIsFeasibleAndOneStepEarlierIsNot) {
  // Replays the LP's inputs through the exact plant (matrix exponential here, not lti::c2dZoh).
  const auto plant = RcLadder().model();
  const auto r = minimumSettlingTime(plant, 1, 3.5);
  ASSERT_EQ(r.inputs.size(), static_cast<size_t>(std::lround(r.horizon / 0.1)));
  const Eigen::MatrixXd a = plant.a;
  const Eigen::MatrixXd phi = (a * 0.01).exp();
  const Eigen::VectorXd gamma = a.inverse() * (phi - Eigen::MatrixXd::Identity(2, 2)) * plant.b;
  Eigen::VectorXd x = r.x0;
  double worst = 0, worstBefore = 0;
  for (int j = 0; j < std::lround(r.horizon / 0.01); ++j) {
    const double t = j * 0.01;
    const double y = x(1);
    if (t >= r.settlingTime - 1e-9) worst = std::max(worst, std::fabs(y - 3.5));
    if (std::fabs(t - (r.settlingTime - 0.01)) < 1e-9) worstBefore = std::fabs(y - 3.5);
    const double u = r.inputs[static_cast<size_t>(j / 10)];
    EXPECT_GE(u, -1e-9);
    EXPECT_LE(u, 5 + 1e-9);
    x = phi * x + gamma * u;
  }
  EXPECT_LE(worst, 0.02 * 3.5 + 1e-6);  // the band, up to GLPK's feasibility tolerance
  EXPECT_NEAR((x - r.x1).norm(), 0, 1e-6);
  // This solution's own output one check earlier is outside (the bound is tight for it).
  EXPECT_GT(worstBefore, 0.02 * 3.5 - 1e-3);
}

// The classical minimum-time transfer to the target equilibrium with |u| limits, continuous in
// time: full drive, one switch to the opposite limit, arrival at x1 exactly, then u1. For the
// ladder the output's derivative is (v1 - v2)/(R2 C2), so x1 = [y1, y1] is where y peaks under
// the opposite drive: the switch time is found by bisection on that peak.
double bangBangSettling(const RcLadder& rc, double y0, double y1) {
  const auto plant = rc.model();
  const Eigen::MatrixXd a = plant.a;
  const Eigen::VectorXd b = plant.b;
  const Eigen::MatrixXd ainv = a.inverse();
  const auto flow = [&](const Eigen::VectorXd& x, double u, double t) -> Eigen::VectorXd {
    const Eigen::MatrixXd e = (a * t).exp();
    return e * x + ainv * (e - Eigen::MatrixXd::Identity(2, 2)) * b * u;
  };
  const double up = y1 > y0 ? 1 : -1;
  const double first = up > 0 ? 5.0 : 0.0, second = up > 0 ? 0.0 : 5.0;
  const Eigen::VectorXd x0 = Eigen::Vector2d(y0, y0);
  // Under the second drive from x, the time at which y stops moving towards y1 (v1 = v2).
  const auto turn = [&](const Eigen::VectorXd& x) {
    double lo = 0, hi = 0.001;
    while (up * (flow(x, second, hi)(0) - flow(x, second, hi)(1)) > 0) lo = hi, hi *= 2;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (up * (flow(x, second, mid)(0) - flow(x, second, mid)(1)) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  double lo = 0, hi = 20;  // switch time
  for (int i = 0; i < 60; ++i) {
    const double ts = 0.5 * (lo + hi);
    const Eigen::VectorXd xs = flow(x0, first, ts);
    const double peak = flow(xs, second, turn(xs))(1);
    (up * (peak - y1) < 0 ? lo : hi) = ts;
  }
  const double tSwitch = 0.5 * (lo + hi);
  const Eigen::VectorXd xs = flow(x0, first, tSwitch);
  const double tArrive = tSwitch + turn(xs);
  // 2 % settling on the same 10-ms check grid as the bound; after arrival y = y1.
  double settle = 0;
  for (int j = 0; j * 0.01 < tArrive + 0.01; ++j) {
    const double t = j * 0.01;
    const double y = t < tSwitch ? flow(x0, first, t)(1) : flow(xs, second, t - tSwitch)(1);
    if (std::fabs(y - y1) > 0.02 * std::fabs(y1)) settle = t + 0.01;
  }
  return settle;
}

TEST(TimeOptimal, AgreesWithContinuousBangBang) {
  // reference-numbers.md: "a continuous bang-bang law with one switch gives the same within
  // 0.01 s"; on the same 10-ms check grid they agree to one check step.
  const RcLadder n;
  const RcLadder slow{n.r1 * 1.2, n.r2 * 1.2, n.c1 * 1.2, n.c2 * 1.2};
  for (const RcLadder& rc : {n, slow}) {
    for (const auto& e : {std::pair{1.0, 3.5}, std::pair{3.5, 1.0}, std::pair{0.0, 3.5}}) {
      const double lp = minimumSettlingTime(rc.model(), e.first, e.second).settlingTime;
      const double bb = bangBangSettling(rc, e.first, e.second);
      EXPECT_NEAR(lp, bb, 0.0101) << e.first << " -> " << e.second << " V, R1 " << rc.r1;
    }
  }
}

TEST(TimeOptimal, BadInput) {
  const auto plant = RcLadder().model();
  EXPECT_THROW(minimumSettlingTime(plant, 1, 0), std::invalid_argument);    // no band
  EXPECT_THROW(minimumSettlingTime(plant, 1, 5.5), std::invalid_argument);  // beyond 5 V
  TimeOptimalOptions o;
  o.ts = 0;
  EXPECT_THROW(minimumSettlingTime(plant, 1, 3.5, o), std::invalid_argument);
  o = TimeOptimalOptions();
  o.uMin = 6;
  EXPECT_THROW(minimumSettlingTime(plant, 1, 3.5, o), std::invalid_argument);
  lazo::lti::StateSpace integrator = plant;
  integrator.a.setZero();
  EXPECT_THROW(minimumSettlingTime(integrator, 1, 3.5), std::invalid_argument);
}

}  // namespace
