// tf <-> ss conversions; the RC ladder against the seed's closed form H(s) (001, eq. 2).
#include "host/lti/conversions.hpp"

#include <gtest/gtest.h>

#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace lti {
namespace {

TEST(LtiConversions, RoundTripKeepsPolesZerosAndGain) {
  const auto g = TransferFunction::fromCoefficients({2, 3, 5}, {1, 4, 6, 8});
  const auto back = toTransferFunction(toStateSpace(g));
  ASSERT_EQ(back.num.size(), 3);
  ASSERT_EQ(back.den.size(), 4);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back.num(i), g.num(i), 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back.den(i), g.den(i), 1e-12);
}

TEST(LtiConversions, BiproperKeepsTheDirectTerm) {
  const auto g = TransferFunction::fromCoefficients({3, 1}, {1, 2});  // 3 - 5/(s + 2)
  const StateSpace s = toStateSpace(g);
  EXPECT_DOUBLE_EQ(s.d(0, 0), 3);
  EXPECT_DOUBLE_EQ(s.c(0, 0), -5);
  const auto back = toTransferFunction(s);
  EXPECT_NEAR(back.dcGain(), 0.5, 1e-14);
}

TEST(LtiConversions, RcLadderMatchesTheSeedsClosedForm) {
  // Seed 001 eq. 2 with R1 = 9.96k, R2 = 9.86k, C1 = 94.5u, C2 = 94.7u (reference-numbers.md:
  // s^2 coefficient 0.87886, s coefficient 2.81817, checked).
  const plant::RcLadder rc;
  const auto h = toTransferFunction(rc.model());
  ASSERT_EQ(h.num.size(), 1) << "the spurious numerator terms must be trimmed";
  const TransferFunction normalised(h.num / h.num(0), h.den / h.num(0));
  EXPECT_NEAR(normalised.den(0), 0.87886, 5e-6);
  EXPECT_NEAR(normalised.den(1), 2.81817, 5e-6);
  EXPECT_NEAR(normalised.den(2), 1.0, 1e-12);
  const auto d = rc.denominator();
  EXPECT_NEAR(normalised.den(0), d(0), 1e-12);
  EXPECT_NEAR(normalised.den(1), d(1), 1e-12);
}

TEST(LtiConversions, DiscreteRealisationKeepsTs) {
  const auto g = TransferFunction::fromCoefficients({1, -0.5}, {1, -1}, 0.1);
  const auto s = toDiscreteStateSpace(g);
  EXPECT_EQ(s.ts, 0.1);
  const auto back = toTransferFunction(s);
  EXPECT_EQ(back.ts, 0.1);
  EXPECT_NEAR(back.num(1), -0.5, 1e-15);
  EXPECT_THROW(toStateSpace(g), std::invalid_argument);
}

}  // namespace
}  // namespace lti
}  // namespace lazo
