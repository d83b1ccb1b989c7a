#include "host/control/state_feedback.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "firmware/core/state_feedback.hpp"
#include "host/control/riccati.hpp"
#include "host/lti/eigenvalues.hpp"

namespace lazo {
namespace control {

namespace {

void requireNonNegative(const Eigen::VectorXd& v, const char* what) {
  if (!v.allFinite() || (v.array() < 0).any()) {
    throw std::invalid_argument(std::string("state feedback: ") + what +
                                " must be finite and >= 0");
  }
}

void requirePositive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("state feedback: ") + what +
                                " must be positive and finite, got " + std::to_string(v));
  }
}

// The plant (SISO, strictly proper), the options and the weights' sizes and signs.
void validate(const lti::StateSpace& plant, const StateFeedbackWeights& weights,
              const StateFeedbackOptions& options) {
  plant.validate();
  if (plant.inputs() != 1 || plant.outputs() != 1) {
    throw std::invalid_argument("state feedback: the plant must be SISO");
  }
  if (plant.d(0, 0) != 0) {
    throw std::invalid_argument("state feedback: the plant must be strictly proper (D = 0)");
  }
  requirePositive(options.ts, "the sample period");
  if (!(options.uMin < options.uMax) || !std::isfinite(options.uMin) ||
      !std::isfinite(options.uMax)) {
    throw std::invalid_argument("state feedback: need finite uMin < uMax");
  }
  const Eigen::Index n = plant.states();
  if (weights.q.size() != n) {
    throw std::invalid_argument("state feedback: Q needs " + std::to_string(n) +
                                " diagonal entries (one per plant state)");
  }
  if (weights.w.size() != n + 1) {
    throw std::invalid_argument("state feedback: the process noise needs " + std::to_string(n + 1) +
                                " entries (states and disturbance)");
  }
  requireNonNegative(weights.q, "Q");
  requireNonNegative(weights.w, "the process noise");
  requirePositive(weights.r, "R");
  requirePositive(weights.v, "the measurement noise");
  requirePositive(weights.w(n), "the disturbance's process noise");
}

// The discrete model with the input disturbance d as an extra state: z = [x; d].
void augment(StateFeedbackDesign& d, Eigen::Index n) {
  d.aa = Eigen::MatrixXd::Zero(n + 1, n + 1);
  d.aa.topLeftCorner(n, n) = d.a;
  d.aa.topRightCorner(n, 1) = d.b;
  d.aa(n, n) = 1;
  d.ba = Eigen::VectorXd::Zero(n + 1);
  d.ba.head(n) = d.b;
  d.ca = Eigen::RowVectorXd::Zero(n + 1);
  d.ca.head(n) = d.c;
}

// Steady state per volt of output: [A - I, B; C, 0] [Nx; Nu] = [0; 1].
void steadyState(StateFeedbackDesign& d, Eigen::Index n) {
  Eigen::MatrixXd ss = Eigen::MatrixXd::Zero(n + 1, n + 1);
  ss.topLeftCorner(n, n) = d.a - Eigen::MatrixXd::Identity(n, n);
  ss.topRightCorner(n, 1) = d.b;
  ss.bottomLeftCorner(1, n) = d.c;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  rhs(n) = 1;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(ss);
  if (!lu.isInvertible()) {
    throw std::invalid_argument(
        "state feedback: no steady state for a constant output (an integrator or a zero at "
        "z = 1)");
  }
  const Eigen::VectorXd nxu = lu.solve(rhs);
  d.nx = nxu.head(n);
  d.nu = nxu(n);
}

// The LQR gain on x, and the reference gain that holds the steady state.
void controllerGains(StateFeedbackDesign& d, const Eigen::MatrixXd& b, Eigen::Index n) {
  const LqrSolution lqr = dlqr(d.a, b, d.weights.q.asDiagonal().toDenseMatrix(),
                               Eigen::MatrixXd::Constant(1, 1, d.weights.r));
  d.k = lqr.k.row(0);
  d.lqrCost = lqr.dare.x;
  d.controllerPoles = lqr.closedLoopPoles;
  d.kaug = Eigen::RowVectorXd::Ones(n + 1);
  d.kaug.head(n) = d.k;
  d.kr = d.nu + (d.k * d.nx)(0);
}

// The current estimator's gain on z, and the split law's gy and pRow built from it.
void observerGains(StateFeedbackDesign& d, Eigen::Index n) {
  const KalmanSolution kf = steadyStateKalman(d.aa, d.ca, d.weights.w.asDiagonal().toDenseMatrix(),
                                              Eigen::MatrixXd::Constant(1, 1, d.weights.v));
  d.m = kf.m.col(0);
  d.covariance = kf.p;
  d.observerPoles = kf.observerPoles;
  d.gy = (d.kaug * d.m)(0);
  d.pRow = -d.kaug * (Eigen::MatrixXd::Identity(n + 1, n + 1) - d.m * d.ca);
}

}  // namespace

StateFeedbackDesign designStateFeedback(const lti::StateSpace& plant,
                                        const StateFeedbackWeights& weights,
                                        const StateFeedbackOptions& options) {
  validate(plant, weights, options);
  const Eigen::Index n = plant.states();
  StateFeedbackDesign d;
  d.plant = plant;
  d.ts = options.ts;
  d.uMin = options.uMin;
  d.uMax = options.uMax;
  d.weights = weights;
  const lti::DiscreteStateSpace dz = lti::c2dZoh(plant, options.ts);
  d.a = dz.a;
  d.b = dz.b.col(0);
  d.c = dz.c.row(0);
  augment(d, n);
  steadyState(d, n);
  controllerGains(d, dz.b, n);
  observerGains(d, n);
  return d;
}

NoiseGains noiseGains(const StateFeedbackDesign& d) {
  const Eigen::Index n = d.a.rows(), na = d.aa.rows();
  // u = ux x + uz z + un n, with the correction folded in (split form, r = 0).
  const Eigen::MatrixXd correct = Eigen::MatrixXd::Identity(na, na) - d.m * d.ca;
  const Eigen::RowVectorXd ux = -d.gy * d.c, uz = d.pRow;
  const double un = -d.gy;
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(n + na, n + na);
  f.topLeftCorner(n, n) = d.a + d.b * ux;
  f.topRightCorner(n, na) = d.b * uz;
  f.bottomLeftCorner(na, n) = d.aa * d.m * d.c + d.ba * ux;
  f.bottomRightCorner(na, na) = d.aa * correct + d.ba * uz;
  Eigen::VectorXd g(n + na);
  g.head(n) = d.b * un;
  g.tail(na) = d.aa * d.m + d.ba * un;
  if (!(lti::eigenvalues(f).cwiseAbs().maxCoeff() < 1)) {
    throw std::runtime_error("noise gains: the loop is not stable");
  }
  // Smith's doubling: P = sum F^k G G' F'^k, each step squaring the power of F.
  Eigen::MatrixXd p = g * g.transpose(), power = f;
  for (int i = 0; i < 64; ++i) {
    const Eigen::MatrixXd next = p + power * p * power.transpose();
    power = power * power;
    const bool done = (next - p).norm() <= 1e-14 * next.norm();
    p = next;
    if (done || power.norm() < 1e-300) break;
  }
  Eigen::RowVectorXd cy = Eigen::RowVectorXd::Zero(n + na), cu(n + na);
  cy.head(n) = d.c;
  cu << ux, uz;
  NoiseGains gains;
  gains.output = std::sqrt(std::max(0.0, cy.dot(p * cy.transpose())));
  gains.input = std::sqrt(std::max(0.0, cu.dot(p * cu.transpose()) + un * un));
  return gains;
}

StateFeedbackLaw::StateFeedbackLaw(const StateFeedbackDesign& design)
    : d_(design),
      zPred_(Eigen::VectorXd::Zero(design.aa.rows())),
      zCorr_(Eigen::VectorXd::Zero(design.aa.rows())),
      scratch_(Eigen::VectorXd::Zero(design.aa.rows())) {
  if (d_.aa.rows() == 0 || d_.m.size() != d_.aa.rows() || d_.pRow.size() != d_.aa.rows()) {
    throw std::invalid_argument("state feedback law: the design is incomplete");
  }
}

void StateFeedbackLaw::initialise(double y, double u) {
  const Eigen::Index n = d_.nx.size();
  zPred_.head(n) = d_.nx * y;
  zPred_(n) = d_.nu * y - u;
  zCorr_ = zPred_;
  y_ = y;
  innovation_ = 0;
  p_ = d_.pRow.dot(zPred_);
}

double StateFeedbackLaw::output(double r, double y) {
  y_ = y;
  r_ = r;
  return p_ + d_.kr * r - d_.gy * y;
}

void StateFeedbackLaw::update(double uApplied) {
  innovation_ = y_ - d_.ca.dot(zPred_);
  zCorr_ = zPred_ + d_.m * innovation_;
  // The firmware's rest of the integral action (core::StateFeedback::update): a reference step
  // of core::kEdgeStepVolts or more starts it; it lasts while u is at a limit and
  // core::kIntegralRestSamples samples more, in which d takes no correction.
  if (std::fabs(r_ - lastR_) >= core::kEdgeStepVolts) integralRest_ = core::kIntegralRestSamples;
  lastR_ = r_;
  const bool rest = integralRest_ > 0;
  if (rest && uApplied > d_.uMin && uApplied < d_.uMax) --integralRest_;
  if (rest) {
    zCorr_(zCorr_.size() - 1) = zPred_(zPred_.size() - 1);
  }
  scratch_.noalias() = d_.aa * zCorr_;
  zPred_ = scratch_ + d_.ba * uApplied;
  p_ = d_.pRow.dot(zPred_);
}

double StateFeedbackLaw::clamp(double u) const {
  return std::min(d_.uMax, std::max(d_.uMin, u));
}

}  // namespace control
}  // namespace lazo
