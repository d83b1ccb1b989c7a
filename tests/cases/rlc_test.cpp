// Seed 000, item 1: the series RLC, its poles, the seed's step rule, Euler's stability bound and
// the exact engine.
#include "host/cases/rlc.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "host/cases/euler.hpp"

namespace lazo {
namespace cases {
namespace {

// Seed numbers: poles -220 +- j927.74, h = 2 pi/(100 wd) = 67.7 us.
TEST(Rlc, SeedPolesAndStepRule) {
  const lti::StateSpace s = SeriesRlc().model();
  const auto p = poles(s.a);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0].real(), -220, 1e-9);
  EXPECT_NEAR(std::abs(p[0].imag()), 927.74, 0.01);  // the seed rounds 927.734
  EXPECT_NEAR(p[1].real(), -220, 1e-9);
  EXPECT_NEAR(p[0].imag(), -p[1].imag(), 1e-9);
  const StepRule r = seedStepRule(s.a);
  EXPECT_TRUE(r.complex);
  EXPECT_NEAR(r.omega, 927.74, 0.01);
  EXPECT_NEAR(r.h, 67.7e-6, 0.05e-6);
}

TEST(Rlc, StateSpaceMatchesTheSeed) {
  const SeriesRlc rlc;
  const lti::StateSpace s = rlc.model();
  EXPECT_DOUBLE_EQ(s.a(0, 0), -220 / 0.5);
  EXPECT_DOUBLE_EQ(s.a(0, 1), -1 / 0.5);
  EXPECT_DOUBLE_EQ(s.a(1, 0), 1 / 2.2e-6);
  EXPECT_DOUBLE_EQ(s.a(1, 1), 0);
  EXPECT_DOUBLE_EQ(s.b(0, 0), 2);
  EXPECT_DOUBLE_EQ(s.c(0, 0), 220);  // the seed's C = [R 0]: vR
  EXPECT_DOUBLE_EQ(s.c(0, 1), 0);
}

// Euler's bound for p = -220 +- j927.74: h < 2 * 220 / |p|^2 = R C (closed formula: |p|^2 =
// 1/(LC), Re p = -R/(2L)); above it the simulation grows, below it decays, and checkEulerStep says
// which.
TEST(Rlc, EulerInstabilityAboveTheBoundIsDetected) {
  const lti::StateSpace s = SeriesRlc().model();
  const double bound = eulerStabilityBound(s.a);
  EXPECT_NEAR(bound, 220 * 2.2e-6, 1e-12);
  EXPECT_TRUE(checkEulerStep(s.a, 67.7e-6).stable);
  const EulerStepCheck above = checkEulerStep(s.a, 1.05 * bound);
  EXPECT_FALSE(above.stable);
  EXPECT_NE(above.warning.find("exceeds the stability bound"), std::string::npos);
  EXPECT_NE(above.warning.find("-220"), std::string::npos) << above.warning;

  // Free response from a charged capacitor (input 0) over 200 ms.
  PiecewiseInput zero{{0}, {Eigen::VectorXd::Zero(1)}};
  auto finalNorm = [&](double h) {
    lti::StateSpace s2 = s;
    Eigen::VectorXd x(2);
    x << 0, 1;
    for (double t = 0; t < 0.2; t += h) x += h * (s2.a * x);
    return x.norm() / 1.0;
  };
  EXPECT_GT(finalNorm(1.05 * bound), 1.5);  // grows: |1 + h p| = 1.0024 per step, 393 steps
  EXPECT_LT(finalNorm(0.95 * bound), 0.5);
  (void)zero;
}

// The exact engine against the closed-form underdamped step of vC:
// vC = V (1 - e^{-sigma t} (cos wd t + sigma/wd sin wd t)), before the first sign change.
TEST(Rlc, ExactEngineMatchesClosedForm) {
  const SeriesRlc rlc;
  const PiecewiseInput in = alternatingSteps(12, 0, 0.01, 0.05);
  std::vector<double> times;
  for (int k = 0; k < 100; ++k) times.push_back(k * 9.9e-5);
  const Trajectory tr = simulateExact(rlc.model(), in, times);
  const double sigma = 220, wd = std::sqrt(1 / (rlc.l * rlc.c) - sigma * sigma);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    const double vc =
        12 * (1 - std::exp(-sigma * t) * (std::cos(wd * t) + sigma / wd * std::sin(wd * t)));
    EXPECT_NEAR(tr.y[k](1), vc, 1e-9 * 12) << t;
    EXPECT_NEAR(tr.y[k](0), rlc.r * tr.y[k](2), 1e-9);  // vR = R i
  }
}

// With the seed's step the Euler run stays within a few percent of the exact solution (the
// seed's Fig. 1); the input sampling alone explains most of it.
TEST(Rlc, EulerWithTheSeedStepIsCloseToExact) {
  const lti::StateSpace s = SeriesRlc().model();
  const PiecewiseInput in = alternatingSteps(12, 0, 0.01, 0.05);
  const double h = seedStepRule(s.a).h;
  const Trajectory eu = simulateEuler(s, in, h, 0.05);
  const Trajectory ex = simulateExact(s, in, eu.t);
  EXPECT_EQ(eu.t.size(), 739u);  // floor(0.05 / 67.7 us) + 1
  double errI = 0, peakI = 0;
  for (std::size_t k = 0; k < eu.t.size(); ++k) {
    errI = std::max(errI, std::abs(eu.y[k](2) - ex.y[k](2)));
    peakI = std::max(peakI, std::abs(ex.y[k](2)));
  }
  EXPECT_LT(errI / peakI, 0.2);
  EXPECT_GT(errI / peakI, 1e-3);  // Euler is not exact: the comparison measures something
}

TEST(Rlc, BadComponentsAreNamed) {
  SeriesRlc bad;
  bad.l = 0;
  try {
    bad.model();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("L must be positive"), std::string::npos);
  }
}

}  // namespace
}  // namespace cases
}  // namespace lazo
