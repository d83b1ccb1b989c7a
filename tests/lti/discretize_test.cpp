// c2d against closed forms: ZOH of a first-order lag and of the seed's PI (the seed's C(z),
// 001 eq. 6), Tustin of a lag, matched pole-zero of the PI.
#include "host/lti/discretize.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace lazo {
namespace lti {
namespace {

using Tf = TransferFunction;

TEST(LtiDiscretize, ZohOfAFirstOrderLag) {
  // 1/(s + a) -> (1 - e^{-aT})/a / (z - e^{-aT}).
  const double a = 2, ts = 0.1, e = std::exp(-a * ts);
  const Tf d = c2d(Tf::fromCoefficients({1}, {1, a}), ts).monic();
  ASSERT_EQ(d.num.size(), 1);
  EXPECT_NEAR(d.num(0), (1 - e) / a, 1e-14);
  EXPECT_NEAR(d.den(1), -e, 1e-14);
  EXPECT_EQ(d.ts, ts);
}

TEST(LtiDiscretize, ZohOfAPlantFarFasterThanTheSamplePeriodIsOneSampleOfDelay) {
  // The RC ladder of 1 Ohm and 1 uF (poles near -3.8e5 and -2.6e6 rad/s, e^(p Ts) = 0 in double):
  // ZOH at 0.1 s is exactly 1/z (closed form). Its companion form has 1e12 beside 1, and the
  // unbalanced exponential gave 0.999996 z / z^2 (with 1 pF: 0 / z^2). With 1 nF (1e18 beside 1)
  // the characteristic polynomials' rounding leaves 1.5e-8.
  for (const auto& [c, tolerance] : {std::pair<double, double>{1e-6, 1e-9}, {1e-9, 1e-7}}) {
    const Tf g = Tf::fromCoefficients({1}, {c * c, 3 * c, 1});
    const Tf d = c2d(g, 0.1).monic();
    ASSERT_EQ(d.den.size(), 3) << c;
    EXPECT_NEAR(d.den(1), 0, 1e-12) << c;
    EXPECT_NEAR(d.den(2), 0, 1e-12) << c;
    ASSERT_GE(d.num.size(), 2) << c;
    EXPECT_NEAR(d.num(d.num.size() - 2), 1, tolerance) << c;  // the z coefficient
    EXPECT_NEAR(d.dcGain(), 1, tolerance) << c;
  }
}

TEST(LtiDiscretize, ZohOfThePiGivesTheSeedsZero) {
  // K (s + a)/s -> K (z - (1 - a T))/(z - 1): with the seed's K = 1.5996, a = 0.4060, T = 0.1 s
  // the zero is 0.9594 (seed 001, eq. 6).
  const double k = 1.5996, a = 0.4060, ts = 0.1;
  const Tf d = c2d(Tf::fromCoefficients({k, k * a}, {1, 0}), ts).monic();
  ASSERT_EQ(d.num.size(), 2);
  EXPECT_NEAR(d.num(0), k, 1e-12);
  EXPECT_NEAR(-d.num(1) / d.num(0), 1 - a * ts, 1e-12);
  EXPECT_NEAR(-d.num(1) / d.num(0), 0.9594, 5e-5);
  EXPECT_NEAR(d.den(1), -1, 1e-12);
}

TEST(LtiDiscretize, TustinOfAFirstOrderLag) {
  // 1/(s + 1) with s = (2/T)(z - 1)/(z + 1): T (z + 1) / ((2 + T) z - (2 - T)).
  const double ts = 0.2;
  const Tf d = c2d(Tf::fromCoefficients({1}, {1, 1}), ts, Discretization::kTustin);
  ASSERT_EQ(d.num.size(), 2);
  EXPECT_NEAR(d.num(0), ts / (2 + ts), 1e-14);
  EXPECT_NEAR(d.num(1), ts / (2 + ts), 1e-14);
  EXPECT_NEAR(d.den(1), -(2 - ts) / (2 + ts), 1e-14);
  EXPECT_NEAR(d.dcGain(), 1.0, 1e-14);
}

TEST(LtiDiscretize, TustinPrewarpMatchesAtTheChosenFrequency) {
  const Tf g = Tf::fromCoefficients({1}, {1, 0.5, 4});
  const double w = 2, ts = 0.25;
  const Tf d = c2d(g, ts, Discretization::kTustin, w);
  EXPECT_NEAR(std::abs(d.frequencyResponse(w) - g.frequencyResponse(w)), 0, 1e-12);
}

TEST(LtiDiscretize, MatchedPiMapsTheZeroByExp) {
  // K (s + a)/s -> Kd (z - e^{-aT})/(z - 1), Kd (1 - e^{-aT})/T = K a (integrator gains equal).
  const double k = 1.6, a = 0.4, ts = 0.1, e = std::exp(-a * ts);
  const Tf d = c2d(Tf::fromCoefficients({k, k * a}, {1, 0}), ts, Discretization::kMatched).monic();
  ASSERT_EQ(d.num.size(), 2);
  EXPECT_NEAR(-d.num(1) / d.num(0), e, 1e-12);
  EXPECT_NEAR(d.num(0), k * a * ts / (1 - e), 1e-12);
}

TEST(LtiDiscretize, MatchedLagKeepsDcGainAndOneDelay) {
  // 6 / ((s + 2)(s + 3)): poles e^{-2T}, e^{-3T}, one zero at -1, DC gain 1.
  const double ts = 0.1;
  const Tf d = c2d(Tf::fromCoefficients({6}, {1, 5, 6}), ts, Discretization::kMatched);
  EXPECT_EQ(d.relativeDegree(), 1);
  EXPECT_NEAR(d.zeros()(0).real(), -1, 1e-12);
  EXPECT_NEAR(d.dcGain(), 1, 1e-12);
}

TEST(LtiDiscretize, RejectsANonPositiveSamplePeriod) {
  const Tf g = Tf::fromCoefficients({1}, {1, 1});
  EXPECT_THROW(c2d(g, 0), std::invalid_argument);
  EXPECT_THROW(c2d(g, -0.1), std::invalid_argument);
  EXPECT_THROW(c2d(c2d(g, 0.1), 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace lti
}  // namespace lazo
