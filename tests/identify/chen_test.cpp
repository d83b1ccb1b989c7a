// Chen's three-point method against synthetic steps of known models (the truth is the model that
// generated the data) and the formulas of notes/toolchain.md.
#include "host/identify/chen.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace lazo {
namespace identify {
namespace {

struct Truth {
  double k, tau1, tau2, tau3, a, t0;
};

struct Log {
  std::vector<double> t, u, y;
};

// Step of K (T3 s + 1)/((T1 s + 1)(T2 s + 1)) from the closed-form solution, sampled every dt,
// with optional Gaussian noise (standard deviation relative to |K A|) from a seeded generator.
Log synthetic(const Truth& m, double dt, double duration, double noise = 0, unsigned seed = 1) {
  Log log;
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0, 1);
  for (long k = 0; k * dt <= duration + 1e-12; ++k) {
    const double t = k * dt;
    const bool on = t >= m.t0 - 1e-12;
    log.t.push_back(t);
    log.u.push_back(on ? m.a : 0);
    const double y = on ? chenModelStep(m.k, m.tau1, m.tau2, m.tau3, m.a, t - m.t0) : 0;
    log.y.push_back(y + noise * std::abs(m.k * m.a) * unit(rng));
  }
  return log;
}

ChenFit fit(const Log& log, const ChenOptions& o = ChenOptions()) {
  const auto steps = findSteps(log.t, log.u, log.y);
  EXPECT_EQ(steps.size(), 1u);
  return fitChen(log.t, log.y, steps.front(), o);
}

double rel(double x, double truth) {
  return std::abs(x / truth - 1);
}

// toolchain.md's example: (T1, T2, T3) = (0.5, 0.1, 0.2) at t1 = 0.2 s, exact points.
TEST(ChenFormulas, ExactPointsGiveTheTruth) {
  const double t1 = 0.2;
  auto k = [&](int i) { return chenModelStep(1, 0.5, 0.1, 0.2, 1, i * t1) - 1; };
  const ChenEstimate e = chenFromPoints(t1, k(1), k(2), k(3));
  ASSERT_TRUE(e.valid) << e.reason;
  EXPECT_GT(e.b, 0);
  EXPECT_NEAR(e.tau1, 0.5, 1e-9);
  EXPECT_NEAR(e.tau2, 0.1, 1e-9);
  EXPECT_NEAR(e.tau3, 0.2, 1e-9);
  EXPECT_NEAR(e.alpha1, std::exp(-t1 / 0.5), 1e-12);
  EXPECT_NEAR(e.alpha2, std::exp(-t1 / 0.1), 1e-12);
}

// Regression: the widely copied beta = (2 k1^3 + 3 k1 k2 + k3 - sqrt(b))/sqrt(b) equals
// -2 (beta + 1) and gives T3 = 0.3 on this example (toolchain.md); lazo must give 0.2.
TEST(ChenFormulas, CopiedWrongBetaIsNotWhatLazoComputes) {
  const double t1 = 0.2;
  auto k = [&](int i) { return chenModelStep(1, 0.5, 0.1, 0.2, 1, i * t1) - 1; };
  const ChenEstimate e = chenFromPoints(t1, k(1), k(2), k(3));
  ASSERT_TRUE(e.valid);
  // The toolchain's formulas, unsorted, written out here independently of lazo's code.
  const double k1 = k(1), k2 = k(2), k3 = k(3);
  const double sb = std::sqrt(e.b), den = 2 * (k1 * k1 + k2);
  const double a1 = (k1 * k2 + k3 - sb) / den, a2 = (k1 * k2 + k3 + sb) / den;
  const double beta = (k1 + a2) / (a1 - a2);
  const double t1u = -t1 / std::log(a1), t2u = -t1 / std::log(a2);
  EXPECT_NEAR(beta * (t1u - t2u) + t1u, 0.2, 1e-9);
  const double wrong = detail::copiedWrongBeta(k1, k2, k3);
  EXPECT_NEAR(wrong, -2 * (beta + 1), 1e-9);
  const double wrongT3 = wrong * (t1u - t2u) + t1u;
  EXPECT_NEAR(wrongT3, 0.3, 1e-9);
  EXPECT_NEAR(e.tau3, 0.2, 1e-9);
  EXPECT_GT(std::abs(e.tau3 - wrongT3), 0.05);
  EXPECT_NEAR(e.beta * (e.tau1 - e.tau2) + e.tau1, e.tau3, 1e-12);
}

TEST(ChenFormulas, ComplexPolesAreRejected) {
  // Underdamped: y = 1 - e^{-t}(cos 3t + sin 3t / 3); b < 0 at any t1.
  auto y = [](double t) { return 1 - std::exp(-t) * (std::cos(3 * t) + std::sin(3 * t) / 3); };
  const double t1 = 0.3;
  const ChenEstimate e = chenFromPoints(t1, y(t1) - 1, y(2 * t1) - 1, y(3 * t1) - 1);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.reason.find("complex"), std::string::npos) << e.reason;
}

// Noise-free logs of known models; tolerances: K 0.1 %, T1 and T2 0.5 %, T3 1 % of the truth
// (what is left is linear interpolation between samples).
TEST(ChenFit, RecoversKnownModelsWithoutNoise) {
  const Truth cases[] = {
      {2.0, 0.5, 0.1, 0.2, 1.5, 1.0},    // toolchain.md's example, with gain and delay
      {0.8, 2.0, 0.3, 0.0, -3.0, 0.5},   // no zero, negative step
      {1.0, 0.05, 0.01, 0.5, 1.0, 0.1},  // zero slower than the poles (overshoot, as ia/Va)
  };
  for (const auto& m : cases) {
    const Log log = synthetic(m, m.tau2 / 100, m.t0 + 15 * m.tau1);
    const ChenFit f = fit(log);
    EXPECT_TRUE(f.automatic);
    EXPECT_LT(rel(f.k, m.k), 1e-3) << m.tau1;
    EXPECT_LT(rel(f.estimate.tau1, m.tau1), 5e-3) << m.tau1;
    EXPECT_LT(rel(f.estimate.tau2, m.tau2), 5e-3) << m.tau1;
    EXPECT_NEAR(f.estimate.tau3, m.tau3, 1e-2 * std::max(m.tau3, m.tau2)) << m.tau1;
    EXPECT_LT(f.rmsRelative, 1e-3);
    EXPECT_NEAR(f.step.t0, m.t0, m.tau2 / 100);  // the first sample at or after the step
    EXPECT_NEAR(f.step.amplitude, m.a, 1e-12);
  }
}

TEST(ChenFit, GivenT1IsUsed) {
  const Truth m{2.0, 0.5, 0.1, 0.2, 1.0, 1.0};
  const Log log = synthetic(m, 1e-3, 8);
  ChenOptions o;
  o.t1 = 0.25;
  const ChenFit f = fit(log, o);
  EXPECT_FALSE(f.automatic);
  EXPECT_DOUBLE_EQ(f.estimate.t1, 0.25);
  EXPECT_LT(rel(f.estimate.tau1, 0.5), 5e-3);
  EXPECT_LT(rel(f.estimate.tau2, 0.1), 5e-3);
  EXPECT_NEAR(f.estimate.tau3, 0.2, 2e-3);
}

// Measurement noise of 0.5 % of |K A| (seeded): with a 21-sample moving average the automatic
// t1 still gives K within 0.5 %, T1 within 3 %, T2 within 15 %, T3 within 0.03 s (the three
// points carry the noise straight into the exponentials; the tolerances are what this noise
// level allows across seeds 1..5).
TEST(ChenFit, RecoversKnownModelWithNoise) {
  const Truth m{2.0, 0.5, 0.1, 0.2, 1.0, 1.0};
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Log log = synthetic(m, 1e-3, 8, 0.005, seed);
    ChenOptions o;
    o.smoothing = 21;
    const ChenFit f = fit(log, o);
    EXPECT_LT(rel(f.k, m.k), 5e-3) << seed;
    EXPECT_LT(rel(f.estimate.tau1, m.tau1), 0.03) << seed;
    EXPECT_LT(rel(f.estimate.tau2, m.tau2), 0.15) << seed;
    EXPECT_NEAR(f.estimate.tau3, m.tau3, 0.03) << seed;
    EXPECT_LT(f.rmsRelative, 0.01) << seed;  // the noise itself is 0.5 %
  }
}

TEST(ChenFit, UnderdampedStepFailsWithAClearMessage) {
  Log log;
  for (int k = 0; k <= 600; ++k) {
    const double t = k * 0.005, tau = t - 0.5;
    log.t.push_back(t);
    log.u.push_back(tau >= 0 ? 1 : 0);
    log.y.push_back(
        tau < 0 ? 0 : 1 - std::exp(-2 * tau) * (std::cos(9.8 * tau) + 0.2 * std::sin(9.8 * tau)));
  }
  try {
    fit(log);
    FAIL() << "an underdamped step must not be fitted";
  } catch (const std::invalid_argument& e) {
    // Either no t1 passes Chen's checks, or those that pass fit badly: both are refusals.
    const std::string m = e.what();
    EXPECT_TRUE(m.find("b <= 0 (complex or repeated poles)") != std::string::npos ||
                m.find("not that of two real poles") != std::string::npos)
        << m;
  }
}

TEST(FindSteps, BadInput) {
  std::vector<double> t(30), u(30, 1.0), y(30, 0.0);
  for (int k = 0; k < 30; ++k) t[k] = k;
  EXPECT_THROW(findSteps(t, u, y), std::invalid_argument);  // constant input
  u[10] = 2;
  t[12] = 11;  // time repeats
  EXPECT_THROW(findSteps(t, u, y), std::invalid_argument);
  std::vector<double> s(5, 0.0);
  EXPECT_THROW(findSteps(s, s, s), std::invalid_argument);  // too few samples
  try {
    findSteps(std::vector<double>(t.begin(), t.begin() + 10), std::vector<double>(10, 1.0),
              std::vector<double>(10, 0.0));
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too few samples (10"), std::string::npos) << e.what();
  }
}

TEST(FindSteps, FindsEverySignChange) {
  std::vector<double> t, u, y;
  for (int k = 0; k < 400; ++k) {
    t.push_back(k * 1e-3);
    const double v = k < 100 ? 0 : (k < 250 ? 12 : -12);
    u.push_back(v);
    y.push_back(0);
  }
  const auto steps = findSteps(t, u, y);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].onset, 100u);
  EXPECT_DOUBLE_EQ(steps[0].amplitude, 12);
  EXPECT_EQ(steps[1].onset, 250u);
  EXPECT_DOUBLE_EQ(steps[1].amplitude, -24);
  EXPECT_EQ(steps[0].end, 250u);
}

}  // namespace
}  // namespace identify
}  // namespace lazo
