// Root locus of 1/(s (s + 2)): s^2 + 2 s + k = 0 (closed form).
#include "host/lti/root_locus.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace lazo {
namespace lti {
namespace {

TEST(LtiRootLocus, SecondOrderClosedForm) {
  const auto loop = TransferFunction::fromCoefficients({1}, {1, 2, 0});
  const auto p1 = closedLoopPoles(loop, 1);  // double pole at -1
  EXPECT_NEAR(p1[0].real(), -1, 1e-7);
  EXPECT_NEAR(p1[1].real(), -1, 1e-7);
  const auto p5 = closedLoopPoles(loop, 5);  // -1 +- 2j
  EXPECT_NEAR(p5[0].real(), -1, 1e-12);
  EXPECT_NEAR(std::fabs(p5[0].imag()), 2, 1e-12);

  const auto locus = rootLocus(loop);
  ASSERT_EQ(locus.branches.size(), 2u);
  EXPECT_EQ(locus.gains.front(), 0);
  // Branches start at the open-loop poles and move continuously.
  const double s0 = std::abs(locus.branches[0].front()), s1 = std::abs(locus.branches[1].front());
  EXPECT_NEAR(std::min(s0, s1), 0, 1e-12);
  EXPECT_NEAR(std::max(s0, s1), 2, 1e-12);
  for (const auto& b : locus.branches) {
    for (size_t j = 0; j + 1 < b.size(); ++j) {
      if (std::abs(b[j]) < 10) {
        EXPECT_LT(std::abs(b[j + 1] - b[j]), 0.2);
      }
    }
  }
}

}  // namespace
}  // namespace lti
}  // namespace lazo
