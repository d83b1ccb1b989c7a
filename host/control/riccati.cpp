#include "host/control/riccati.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "host/lti/eigenvalues.hpp"

namespace lazo {
namespace control {

namespace {

void requireSymmetric(const Eigen::MatrixXd& m, const char* what) {
  if (!m.allFinite()) throw std::invalid_argument(std::string("Riccati: ") + what + " not finite");
  const double scale = std::max(1.0, m.norm());
  if ((m - m.transpose()).norm() > 1e-12 * scale) {
    throw std::invalid_argument(std::string("Riccati: ") + what + " must be symmetric");
  }
}

double residualOf(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                  const Eigen::MatrixXd& r, const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd bxa = b.transpose() * x * a;
  const Eigen::MatrixXd rhs =
      a.transpose() * x * a - bxa.transpose() * (r + b.transpose() * x * b).ldlt().solve(bxa) + q;
  return (x - rhs).norm() / std::max(1.0, x.norm());
}

}  // namespace

DareSolution solveDare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                       const Eigen::MatrixXd& r) {
  const auto n = a.rows();
  if (a.cols() != n || b.rows() != n || q.rows() != n || q.cols() != n || r.rows() != b.cols() ||
      r.cols() != b.cols() || n == 0 || b.cols() == 0) {
    throw std::invalid_argument("Riccati: shapes must be A n x n, B n x m, Q n x n, R m x m");
  }
  if (!a.allFinite() || !b.allFinite()) throw std::invalid_argument("Riccati: A, B not finite");
  requireSymmetric(q, "Q");
  requireSymmetric(r, "R");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> qe(q);
  if (qe.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, q.norm())) {
    throw std::invalid_argument("Riccati: Q must be positive semi-definite");
  }
  const Eigen::LLT<Eigen::MatrixXd> rl(r);
  if (rl.info() != Eigen::Success) {
    throw std::invalid_argument("Riccati: R must be positive definite");
  }
  // SDA: A_k -> 0, G_k -> the dual solution, H_k -> X, each step doubling the horizon of the
  // underlying Riccati recursion; I + G H is invertible since G, H >= 0.
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd ak = a;
  Eigen::MatrixXd gk = b * rl.solve(b.transpose());
  gk = 0.5 * (gk + gk.transpose());
  Eigen::MatrixXd hk = q;
  DareSolution s;
  constexpr int kMaxIterations = 60;  // 2^60 steps of the recursion: beyond any converging case
  for (int it = 1;; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> w(identity + gk * hk);
    const Eigen::MatrixXd wa = w.solve(ak);  // (I + G H)^-1 A
    const Eigen::MatrixXd wg = w.solve(gk);  // (I + G H)^-1 G
    Eigen::MatrixXd gNext = gk + ak * wg * ak.transpose();
    Eigen::MatrixXd hNext = hk + ak.transpose() * hk * wa;
    ak = ak * wa;
    gNext = 0.5 * (gNext + gNext.transpose());
    hNext = 0.5 * (hNext + hNext.transpose());
    const double change = (hNext - hk).norm();
    hk = hNext;
    gk = gNext;
    if (!hk.allFinite()) break;
    if (change <= 1e-15 * std::max(1.0, hk.norm()) || ak.norm() < 1e-300) {
      s.iterations = it;
      break;
    }
    if (it >= kMaxIterations) break;
  }
  if (s.iterations == 0) {
    throw std::runtime_error(
        "Riccati: the doubling did not converge (no stabilising solution: is (A, B) "
        "stabilisable and (A, Q) free of unobservable modes on the unit circle?)");
  }
  s.x = hk;
  s.residual = residualOf(a, b, q, r, s.x);
  if (!(s.residual < 1e-9)) {
    throw std::runtime_error("Riccati: residual " + std::to_string(s.residual) + " too large");
  }
  return s;
}

LqrSolution dlqr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                 const Eigen::MatrixXd& r) {
  LqrSolution l;
  l.dare = solveDare(a, b, q, r);
  const Eigen::MatrixXd& x = l.dare.x;
  l.k = (r + b.transpose() * x * b).ldlt().solve(b.transpose() * x * a);
  l.closedLoopPoles = lti::eigenvalues(a - b * l.k);
  if (!(l.closedLoopPoles.cwiseAbs().maxCoeff() < 1)) {
    throw std::runtime_error("dlqr: the closed loop is not stable");
  }
  return l;
}

KalmanSolution steadyStateKalman(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                 const Eigen::MatrixXd& w, const Eigen::MatrixXd& v) {
  if (c.cols() != a.rows()) throw std::invalid_argument("Kalman: C must have n columns");
  KalmanSolution k;
  // The filter's covariance recursion is the control DARE of the dual system (A', C', W, V).
  k.dare = solveDare(a.transpose(), c.transpose(), w, v);
  k.p = k.dare.x;
  k.m = k.p * c.transpose() * (c * k.p * c.transpose() + v).inverse();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(a.rows(), a.rows());
  k.pFiltered = (identity - k.m * c) * k.p;
  k.pFiltered = 0.5 * (k.pFiltered + k.pFiltered.transpose());
  k.observerPoles = lti::eigenvalues(a * (identity - k.m * c));
  if (!(k.observerPoles.cwiseAbs().maxCoeff() < 1)) {
    throw std::runtime_error("Kalman: the estimator is not stable");
  }
  return k;
}

}  // namespace control
}  // namespace lazo
