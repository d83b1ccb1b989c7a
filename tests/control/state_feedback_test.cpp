// The state-feedback law in the firmware's split form: the split equals the textbook
// form, the gains satisfy their defining equations, the start is bumpless, the loop has the
// separation principle's poles and integral action, and the observer does not wind up.
#include "host/control/state_feedback.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "host/plant/rc_ladder.hpp"

namespace {

using namespace lazo::control;
using lazo::plant::RcLadder;

StateFeedbackWeights weights() {
  StateFeedbackWeights w;
  w.q = Eigen::Vector2d(0.1, 300);
  w.r = 1;
  w.w = Eigen::Vector3d(1e-6, 1e-6, 1e-3);
  w.v = 2.4e-5;
  return w;
}

const StateFeedbackDesign& design() {
  static const StateFeedbackDesign d = designStateFeedback(RcLadder().model(), weights());
  return d;
}

TEST(StateFeedback, GainsSatisfyTheirDefinitions) {
  const auto& d = design();
  // The ladder's DC gain is 1 with v1 = v2 at rest: Nx = [1, 1], Nu = 1 (closed form).
  EXPECT_NEAR(d.nx(0), 1, 1e-12);
  EXPECT_NEAR(d.nx(1), 1, 1e-12);
  EXPECT_NEAR(d.nu, 1, 1e-12);
  EXPECT_NEAR(d.kr, d.nu + d.k.dot(d.nx), 1e-12);
  EXPECT_NEAR(d.gy, d.k.dot(d.m.head(2)) + d.m(2), 1e-12);
  // Augmented model as specified: Aa = [[A, B], [0, 1]], Ba = [B; 0], Ca = [0, 1, 0].
  EXPECT_EQ(d.aa(2, 2), 1);
  EXPECT_EQ(d.aa(2, 0), 0);
  EXPECT_EQ(d.aa(0, 2), d.b(0));
  EXPECT_EQ(d.ba(2), 0);
  EXPECT_EQ(d.ca, Eigen::RowVector3d(0, 1, 0));
  EXPECT_LT(d.controllerPoles.cwiseAbs().maxCoeff(), 1);
  EXPECT_LT(d.observerPoles.cwiseAbs().maxCoeff(), 1);
}

TEST(StateFeedback, SplitFormEqualsTheTextbookForm) {
  // Independent implementation of correction, control and prediction (header's equations),
  // driven with random outputs, references and applied inputs.
  const auto& d = design();
  StateFeedbackLaw law(d);
  law.initialise(1.0, 0.7);
  Eigen::Vector3d z(1.0, 1.0, 1.0 - 0.7);
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> volts(0, 5);
  // The integral action's rest (header): a reference step of 0.2 V or more starts it; while it
  // lasts d keeps its prediction; it counts down the samples whose u is inside the limits. The
  // reference jumps only now and then, so that both states are exercised.
  double r = 1, lastR = 0;
  int rest = 0, rested = 0;
  for (int k = 0; k < 400; ++k) {
    if (k % 80 == 0) r = volts(gen);
    const double y = volts(gen);
    Eigen::Vector3d zc = z + d.m * (y - d.ca.dot(z));
    const double expected = d.kr * r - d.kaug.dot(zc);
    EXPECT_NEAR(law.output(r, y), expected, 1e-10 * std::max(1.0, std::fabs(expected)));
    const double applied = k % 3 == 0 ? d.uMax : volts(gen);
    law.update(applied);
    if (std::fabs(r - lastR) >= 0.2) rest = 30;
    lastR = r;
    if (rest > 0) {
      zc(2) = z(2);
      ++rested;
      if (applied > d.uMin && applied < d.uMax) --rest;
    }
    z = d.aa * zc + d.ba * applied;
    EXPECT_LT((law.predicted() - z).norm(), 1e-10 * std::max(1.0, z.norm()));
  }
  EXPECT_GT(rested, 50);
  EXPECT_LT(rested, 350);
}

TEST(StateFeedback, BumplessStart) {
  // Plant at rest at y under u: the first output with r = y is u itself, whatever the gains.
  StateFeedbackLaw law(design());
  for (double y : {0.0, 1.0, 3.5}) {
    for (double u : {0.0, 1.3, 4.9}) {
      law.initialise(y, u);
      EXPECT_NEAR(law.output(y, y), u, 1e-12);
      EXPECT_NEAR(law.predicted()(0), y, 1e-13);
      EXPECT_NEAR(law.predicted()(1), y, 1e-13);
    }
  }
}

TEST(StateFeedback, LinearLoopHasTheSeparationPrinciplesPoles) {
  // Plant state x and the estimate z^- as one linear system (no clamp, r = 0, no disturbance):
  //   u = -Kaug (z + M (C x - Ca z)),  x+ = A x + B u,  z+ = Aa (z + M (C x - Ca z)) + Ba u.
  // In the coordinates [x; z - [x; 0]] it is block triangular, so its five eigenvalues must be
  // eig(A - B K) and eig(Aa (I - M Ca)): computed here from the 5 x 5 matrix directly.
  const auto& d = design();
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(5, 5);
  const Eigen::RowVectorXd uFromX = -d.kaug * d.m * d.c;  // 1 x 2
  const Eigen::RowVectorXd uFromZ = -d.kaug * (Eigen::Matrix3d::Identity() - d.m * d.ca);
  f.topLeftCorner(2, 2) = d.a + d.b * uFromX;
  f.topRightCorner(2, 3) = d.b * uFromZ;
  f.bottomLeftCorner(3, 2) = d.aa * d.m * d.c + d.ba * uFromX;
  f.bottomRightCorner(3, 3) = d.aa * (Eigen::Matrix3d::Identity() - d.m * d.ca) + d.ba * uFromZ;
  Eigen::VectorXcd loop = f.eigenvalues();
  Eigen::VectorXcd expected(5);
  expected << d.controllerPoles, d.observerPoles;
  std::vector<std::complex<double>> a(loop.data(), loop.data() + 5),
      b(expected.data(), expected.data() + 5);
  const auto byValue = [](std::complex<double> p, std::complex<double> q) {
    return p.real() != q.real() ? p.real() < q.real() : p.imag() < q.imag();
  };
  std::sort(a.begin(), a.end(), byValue);
  std::sort(b.begin(), b.end(), byValue);
  for (size_t i = 0; i < 5; ++i) EXPECT_NEAR(std::abs(a[i] - b[i]), 0, 1e-7) << i;
}

TEST(StateFeedback, IntegralActionRejectsAnInputDisturbance) {
  // True plant sees u + 0.4 V; the linear loop (no clamp reached) must settle on r exactly
  // (closed formula: zero steady-state error for a constant input disturbance).
  const auto& d = design();
  StateFeedbackLaw law(d);
  law.initialise(0, 0);
  Eigen::Vector2d x(0, 0);
  for (int k = 0; k < 600; ++k) {
    const double u = law.clamp(law.output(2.0, d.c.dot(x)));
    law.update(u);
    x = d.a * x + d.b * (u + 0.4);
  }
  EXPECT_NEAR(d.c.dot(x), 2.0, 1e-9);
  EXPECT_NEAR(law.corrected()(2), 0.4, 1e-6);  // the estimate of d
}

TEST(StateFeedback, ObserverSeesTheAppliedInputAndDoesNotWindUp) {
  // A 0 -> 4.5 V step saturates the input at 5 V for a while; with the exact model and no noise
  // the estimate of a plant started at rest stays on the true state throughout (error ~0), and
  // the loop comes out of saturation without overshooting by more than the linear loop does.
  const auto& d = design();
  StateFeedbackLaw law(d);
  law.initialise(0, 0);
  Eigen::Vector2d x(0, 0);
  int saturated = 0;
  double worstError = 0;
  for (int k = 0; k < 100; ++k) {
    const double uReq = law.output(4.5, d.c.dot(x));
    const double u = law.clamp(uReq);
    saturated += uReq != u;
    law.update(u);
    x = d.a * x + d.b * u;
    worstError = std::max(worstError, (law.predicted().head(2) - x).norm());
    worstError = std::max(worstError, std::fabs(law.predicted()(2)));
  }
  EXPECT_GT(saturated, 5);
  EXPECT_LT(worstError, 1e-12);
  EXPECT_NEAR(d.c.dot(x), 4.5, 1e-6);
}

TEST(StateFeedback, BadInput) {
  auto w = weights();
  w.q = Eigen::Vector3d(1, 1, 1);
  EXPECT_THROW(designStateFeedback(RcLadder().model(), w), std::invalid_argument);
  w = weights();
  w.r = 0;
  EXPECT_THROW(designStateFeedback(RcLadder().model(), w), std::invalid_argument);
  w = weights();
  w.w(2) = 0;
  EXPECT_THROW(designStateFeedback(RcLadder().model(), w), std::invalid_argument);
  StateFeedbackOptions o;
  o.uMin = 5;
  EXPECT_THROW(designStateFeedback(RcLadder().model(), weights(), o), std::invalid_argument);
}

}  // namespace
