// Polynomial helpers against hand-expanded products (closed forms).
#include "host/lti/polynomial.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace lazo {
namespace lti {
namespace {

std::vector<double> sortedReal(const Eigen::VectorXcd& r) {
  std::vector<double> v;
  for (Eigen::Index i = 0; i < r.size(); ++i) v.push_back(r(i).real());
  std::sort(v.begin(), v.end());
  return v;
}

TEST(LtiPolynomial, RootsOfAProductOfLinearFactors) {
  // (s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6.
  Eigen::VectorXd p(4);
  p << 1, 6, 11, 6;
  const auto r = sortedReal(polyRoots(p));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0], -3, 1e-12);
  EXPECT_NEAR(r[1], -2, 1e-12);
  EXPECT_NEAR(r[2], -1, 1e-12);
}

TEST(LtiPolynomial, RootsAtTheOriginAreExact) {
  Eigen::VectorXd p(4);
  p << 2, 4, 0, 0;  // 2 s^2 (s + 2)
  const auto r = sortedReal(polyRoots(p));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r[0], -2);
  EXPECT_EQ(r[1], 0.0);
  EXPECT_EQ(r[2], 0.0);
}

TEST(LtiPolynomial, FromRootsMultiplyAddEvaluate) {
  Eigen::VectorXcd roots(2);
  roots << std::complex<double>(-1, 2), std::complex<double>(-1, -2);  // s^2 + 2 s + 5
  const Eigen::VectorXd p = polyFromRoots(roots);
  ASSERT_EQ(p.size(), 3);
  EXPECT_NEAR(p(0), 1, 1e-15);
  EXPECT_NEAR(p(1), 2, 1e-15);
  EXPECT_NEAR(p(2), 5, 1e-15);
  Eigen::VectorXd a(2), b(2);
  a << 1, 1;
  b << 1, -1;
  const Eigen::VectorXd c = polyMultiply(a, b);  // s^2 - 1
  EXPECT_EQ(c(0), 1);
  EXPECT_EQ(c(1), 0);
  EXPECT_EQ(c(2), -1);
  const Eigen::VectorXd d = polyAdd(c, a);  // s^2 + s
  EXPECT_EQ(polyEval(d, 2.0), 6.0);
  EXPECT_EQ(polyDegree(polyTrim(Eigen::Vector3d(0, 0, 3))), 0);
  EXPECT_EQ(polyPower(a, 3)(1), 3.0);  // (s + 1)^3 = s^3 + 3 s^2 + ...
}

}  // namespace
}  // namespace lti
}  // namespace lazo
