// Transfer functions: poles, zeros, damping and interconnections against closed forms.
#include "host/lti/transfer_function.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace lazo {
namespace lti {
namespace {

using Tf = TransferFunction;

TEST(LtiTransferFunction, DampOfAnUnderdampedSecondOrder) {
  // wn^2 / (s^2 + 2 zeta wn s + wn^2) with wn = 2, zeta = 0.5: poles -1 +- j sqrt(3).
  const Tf g = Tf::fromCoefficients({4}, {1, 2, 4});
  const auto info = damp(g);
  ASSERT_EQ(info.size(), 2u);
  for (const auto& p : info) {
    EXPECT_NEAR(p.naturalFrequency, 2.0, 1e-12);
    EXPECT_NEAR(p.damping, 0.5, 1e-12);
    EXPECT_NEAR(p.timeConstant, 1.0, 1e-12);
    EXPECT_NEAR(std::fabs(p.pole.imag()), std::sqrt(3.0), 1e-12);
  }
  EXPECT_DOUBLE_EQ(g.dcGain(), 1.0);
}

TEST(LtiTransferFunction, DiscretePoleDampUsesLogMap) {
  // z = e^{-0.5 * 0.1}: s = -0.5 rad/s, zeta = 1.
  const Tf g = Tf::fromCoefficients({1}, {1, -std::exp(-0.05)}, 0.1);
  const auto info = damp(g);
  ASSERT_EQ(info.size(), 1u);
  EXPECT_NEAR(info[0].naturalFrequency, 0.5, 1e-12);
  EXPECT_NEAR(info[0].damping, 1.0, 1e-12);
  EXPECT_NEAR(g.dcGain(), 1.0 / (1 - std::exp(-0.05)), 1e-9);
}

TEST(LtiTransferFunction, ZerosAndIntegratorDcGain) {
  const Tf pi = Tf::fromCoefficients({2, 0.8}, {1, 0});  // 2 (s + 0.4) / s
  ASSERT_EQ(pi.zeros().size(), 1);
  EXPECT_NEAR(pi.zeros()(0).real(), -0.4, 1e-15);
  EXPECT_TRUE(std::isinf(pi.dcGain()));
  EXPECT_EQ(pi.relativeDegree(), 0);
}

TEST(LtiTransferFunction, FeedbackOfAnIntegratorIsAFirstOrderLag) {
  // 1/s under unity feedback: 1 / (s + 1).
  const Tf t = feedback(Tf::fromCoefficients({1}, {1, 0}));
  EXPECT_NEAR(t.poles()(0).real(), -1, 1e-15);
  EXPECT_NEAR(t.dcGain(), 1, 1e-15);
  const Tf s = series(Tf::fromCoefficients({1}, {1, 1}), Tf::fromCoefficients({3}, {1, 2}));
  EXPECT_NEAR(s.dcGain(), 1.5, 1e-15);
  const Tf p = parallel(Tf::fromCoefficients({1}, {1, 1}), Tf::gain(1));
  EXPECT_NEAR(p.dcGain(), 2, 1e-15);
  const Tf positive = feedback(Tf::gain(0.5), Tf::gain(1), +1);  // 0.5 / (1 - 0.5)
  EXPECT_NEAR(positive.dcGain(), 1, 1e-15);
}

TEST(LtiTransferFunction, MinrealCancelsACommonFactor) {
  // (s + 1) / ((s + 1)(s + 2)) -> 1 / (s + 2).
  const Tf g = minreal(Tf::fromCoefficients({1, 1}, {1, 3, 2}));
  EXPECT_EQ(g.order(), 1);
  EXPECT_NEAR(g.poles()(0).real(), -2, 1e-12);
  EXPECT_NEAR(g.dcGain(), 0.5, 1e-12);
}

TEST(LtiTransferFunction, BadInputIsRejectedWithAReason) {
  try {
    Tf::fromCoefficients({1, 0, 0}, {1, 1});
    FAIL() << "improper TF accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("improper"), std::string::npos);
  }
  try {
    Tf::fromCoefficients({1}, {0, 1, 1});
    FAIL() << "zero leading coefficient accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leading"), std::string::npos);
  }
  EXPECT_THROW(Tf::fromCoefficients({1}, {1, 1}, -0.1), std::invalid_argument);
  EXPECT_THROW(Tf::fromCoefficients({1}, {1, NAN}), std::invalid_argument);
  EXPECT_THROW(series(Tf::gain(1, 0.1), Tf::gain(1)), std::invalid_argument);
}

TEST(LtiTransferFunction, TextForm) {
  EXPECT_EQ(Tf::fromCoefficients({2, 1}, {1, 3, 0}).toString(), "(2 s + 1) / (s^2 + 3 s)");
  EXPECT_EQ(Tf::fromCoefficients({1}, {1, -1}, 0.1).toString(), "1 / (z - 1)");
}

}  // namespace
}  // namespace lti
}  // namespace lazo
