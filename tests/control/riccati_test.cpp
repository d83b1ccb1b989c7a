// DARE, dlqr and the steady-state Kalman filter against closed forms, a published
// example, and independent recursions (the finite-horizon Riccati recursion run to convergence).
#include "host/control/riccati.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "host/lti/state_space.hpp"
#include "host/plant/rc_ladder.hpp"

namespace {

using Eigen::MatrixXd;
using lazo::control::dlqr;
using lazo::control::solveDare;
using lazo::control::steadyStateKalman;

MatrixXd scalar(double v) {
  return MatrixXd::Constant(1, 1, v);
}

// Scalar DARE x = a^2 x - a^2 b^2 x^2 / (r + b^2 x) + q, i.e.
// b^2 x^2 + (r (1 - a^2) - q b^2) x - q r = 0, the positive root.
double scalarDare(double a, double b, double q, double r) {
  const double p = r * (1 - a * a) - q * b * b;
  return (-p + std::sqrt(p * p + 4 * b * b * q * r)) / (2 * b * b);
}

TEST(Riccati, ScalarClosedForm) {
  for (const auto& c :
       {std::array<double, 4>{0.9, 0.5, 1, 2}, std::array<double, 4>{1.5, 1, 1, 1},
        std::array<double, 4>{-0.3, 2, 0.1, 10}, std::array<double, 4>{2, 0.1, 5, 0.01}}) {
    const double a = c[0], b = c[1], q = c[2], r = c[3];
    const auto l = dlqr(scalar(a), scalar(b), scalar(q), scalar(r));
    const double x = scalarDare(a, b, q, r);
    EXPECT_NEAR(l.dare.x(0, 0), x, 1e-12 * std::max(1.0, x));
    EXPECT_NEAR(l.k(0, 0), a * b * x / (r + b * b * x), 1e-12 * std::max(1.0, x));
    EXPECT_LT(std::abs(l.closedLoopPoles(0)), 1);
  }
  // A = B = Q = R = 1: x^2 - x - 1 = 0, the golden ratio.
  EXPECT_NEAR(solveDare(scalar(1), scalar(1), scalar(1), scalar(1)).x(0, 0), (1 + std::sqrt(5)) / 2,
              1e-14);
}

TEST(Riccati, Laub1979Example3) {
  // A. J. Laub, "A Schur method for solving algebraic Riccati equations", IEEE TAC 24(6), 1979,
  // Example 3 (two inputs); its solution as transcribed to 15 digits in public test suites,
  // checked here to 1e-9 relative.
  MatrixXd a(2, 2), b(2, 2), q(2, 2), r(2, 2), x(2, 2);
  a << 0.9512, 0, 0, 0.9048;
  b << 4.877, 4.877, -1.1895, 3.569;
  r << 1 / 3., 0, 0, 3;
  q << 0.005, 0, 0, 0.02;
  x << 0.010459082320970, 0.003224644477419, 0.003224644477419, 0.050397741135643;
  const auto s = solveDare(a, b, q, r);
  EXPECT_LT((s.x - x).norm() / x.norm(), 1e-9);
  EXPECT_LT(s.residual, 1e-13);
}

TEST(Riccati, LadderAgreesWithTheConvergedRecursion) {
  // The plant of seed 001 at 0.1 s, weights like the design's: the DARE's X must equal the
  // limit of X(j+1) = A'X(j)A - A'X(j)B (R + B'X(j)B)^-1 B'X(j)A + Q from X(0) = Q, which
  // converges for this stable, controllable pair (iterated here until it stops changing).
  const auto dz = lazo::lti::c2dZoh(lazo::plant::RcLadder().model(), 0.1);
  MatrixXd q = MatrixXd::Zero(2, 2);
  q(0, 0) = 0.1;
  q(1, 1) = 300;
  const MatrixXd r = scalar(1);
  const auto l = dlqr(dz.a, dz.b, q, r);
  MatrixXd x = q;
  for (int i = 0; i < 100000; ++i) {
    const MatrixXd bxa = dz.b.transpose() * x * dz.a;
    const MatrixXd next = dz.a.transpose() * x * dz.a -
                          bxa.transpose() * (r + dz.b.transpose() * x * dz.b).inverse() * bxa + q;
    const bool done = (next - x).norm() <= 1e-15 * next.norm();
    x = next;
    if (done) break;
  }
  EXPECT_LT((l.dare.x - x).norm() / x.norm(), 1e-10);
  EXPECT_LT(l.dare.residual, 1e-12);
  EXPECT_LT(l.closedLoopPoles.cwiseAbs().maxCoeff(), 1);
  EXPECT_LE(l.dare.iterations, 20);
}

TEST(Riccati, KalmanScalarClosedForm) {
  // x(k+1) = a x + w, y = x + v: P = a^2 P - a^2 P^2 / (P + V) + W is the scalar DARE with
  // b = 1; M = P / (P + V); the estimator pole a (1 - M).
  const double a = 0.95, w = 0.01, v = 0.1;
  const auto k = steadyStateKalman(scalar(a), scalar(1), scalar(w), scalar(v));
  const double p = scalarDare(a, 1, w, v);
  EXPECT_NEAR(k.p(0, 0), p, 1e-14);
  EXPECT_NEAR(k.m(0, 0), p / (p + v), 1e-14);
  EXPECT_NEAR(k.pFiltered(0, 0), p * v / (p + v), 1e-14);
  EXPECT_NEAR(k.observerPoles(0).real(), a * v / (p + v), 1e-14);
}

TEST(Riccati, KalmanOnTheDisturbanceModelAgreesWithTheFilterRecursion) {
  // The augmented model of the design [v1, v2, d] (d constant, a marginally stable mode): the
  // time-varying filter's a priori covariance P(k+1) = A (P - P C'(C P C' + V)^-1 C P) A' + W
  // from P(0) = W converges to the steady state (detectable, d driven by its own noise).
  const auto dz = lazo::lti::c2dZoh(lazo::plant::RcLadder().model(), 0.1);
  MatrixXd aa = MatrixXd::Zero(3, 3);
  aa.topLeftCorner(2, 2) = dz.a;
  aa.topRightCorner(2, 1) = dz.b;
  aa(2, 2) = 1;
  MatrixXd ca = MatrixXd::Zero(1, 3);
  ca(0, 1) = 1;
  const MatrixXd w = Eigen::Vector3d(1e-6, 1e-6, 1e-3).asDiagonal();
  const MatrixXd v = scalar(2.4e-5);
  const auto k = steadyStateKalman(aa, ca, w, v);
  MatrixXd p = w;
  for (int i = 0; i < 100000; ++i) {
    const MatrixXd pc = p * ca.transpose();
    const MatrixXd next =
        aa * (p - pc * (ca * pc + v).inverse() * pc.transpose()) * aa.transpose() + w;
    const bool done = (next - p).norm() <= 1e-16 * next.norm();
    p = next;
    if (done) break;
  }
  EXPECT_LT((k.p - p).norm() / p.norm(), 1e-10);
  const MatrixXd m = p * ca.transpose() / (ca * p * ca.transpose() + v)(0, 0);
  EXPECT_LT((k.m - m).norm() / m.norm(), 1e-10);
  EXPECT_LT(k.observerPoles.cwiseAbs().maxCoeff(), 1);
}

TEST(Riccati, NoStabilisingSolution) {
  // An unstable mode the input cannot reach: no stabilising solution.
  MatrixXd a = MatrixXd::Zero(2, 2);
  a << 2, 0, 0, 0.5;
  MatrixXd b(2, 1);
  b << 0, 1;
  EXPECT_THROW(dlqr(a, b, MatrixXd::Identity(2, 2), scalar(1)), std::runtime_error);
  EXPECT_THROW(dlqr(a, b, MatrixXd::Identity(2, 2), scalar(-1)), std::invalid_argument);
  EXPECT_THROW(dlqr(a, b, -MatrixXd::Identity(2, 2), scalar(1)), std::invalid_argument);
  EXPECT_THROW(dlqr(a, b, MatrixXd::Identity(3, 3), scalar(1)), std::invalid_argument);
}

}  // namespace
