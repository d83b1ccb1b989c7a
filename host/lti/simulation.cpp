#include "host/lti/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "host/lti/conversions.hpp"

namespace lazo {
namespace lti {

namespace {

// First-order-hold step: with u(t) = u0 + (u1 - u0) t / h on [0, h], expm of
// [[A, B, 0], [0, 0, I/h], [0, 0, 0]] h gives x(h) = Phi x + G0 u0 + G1 (u1 - u0).
struct FohStep {
  Eigen::MatrixXd phi, g0, g1;
};

FohStep fohStep(const StateSpace& sys, double h) {
  const auto n = sys.states(), m = sys.inputs();
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n + 2 * m, n + 2 * m);
  big.topLeftCorner(n, n) = sys.a * h;
  big.block(0, n, n, m) = sys.b * h;
  big.block(n, n + m, m, m) = Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd e = big.exp();
  return {e.topLeftCorner(n, n), e.block(0, n, n, m), e.block(0, n + m, n, m)};
}

// Steps on a computed grid differ in the last bits; treat them as one length.
template <class T, class Make>
const T& cached(std::map<double, T>& cache, double h, Make make) {
  auto it = cache.lower_bound(h * (1 - 1e-10));
  if (it != cache.end() && it->first <= h * (1 + 1e-10)) return it->second;
  if (cache.size() > 4096) cache.clear();
  return cache.emplace(h, make(h)).first->second;
}

void checkTime(const std::vector<double>& t, const std::vector<double>& u) {
  if (t.size() != u.size()) throw std::invalid_argument("simulate: t and u differ in length");
  if (t.empty()) throw std::invalid_argument("simulate: no samples");
  for (size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) throw std::invalid_argument("simulate: time must increase");
  }
}

}  // namespace

std::vector<double> timeGrid(double tEnd, double dt) {
  if (!(dt > 0) || !(tEnd >= 0) || !std::isfinite(tEnd)) {
    throw std::invalid_argument("time grid: need dt > 0 and a finite tEnd >= 0");
  }
  const auto n = static_cast<size_t>(std::floor(tEnd / dt + 1e-9));
  std::vector<double> t(n + 1);
  for (size_t i = 0; i <= n; ++i) t[i] = static_cast<double>(i) * dt;
  return t;
}

TimeResponse simulate(const StateSpace& sys, const std::vector<double>& t,
                      const std::vector<double>& u, InputHold hold, const Eigen::VectorXd& x0) {
  sys.validate();
  if (sys.inputs() != 1) throw std::invalid_argument("simulate: the model must have one input");
  checkTime(t, u);
  Eigen::VectorXd x = x0.size() ? x0 : Eigen::VectorXd::Zero(sys.states());
  if (x.size() != sys.states()) throw std::invalid_argument("simulate: x0 has the wrong size");
  TimeResponse r;
  r.t = t;
  r.u = u;
  r.y.assign(static_cast<size_t>(sys.outputs()), std::vector<double>(t.size()));
  std::map<double, DiscreteStateSpace> zoh;
  std::map<double, FohStep> foh;
  // The loop runs tens of thousands of times per design evaluation: no allocation inside it,
  // and the discretisation is looked up only when the step length changes.
  const Eigen::VectorXd dcol = sys.d.col(0);
  Eigen::VectorXd y(sys.outputs()), next(sys.states());
  double lastH = -1;
  const DiscreteStateSpace* z = nullptr;
  const FohStep* f = nullptr;
  for (size_t i = 0; i < t.size(); ++i) {
    y.noalias() = sys.c * x;
    y += dcol * u[i];
    for (Eigen::Index j = 0; j < y.size(); ++j) r.y[static_cast<size_t>(j)][i] = y(j);
    if (i + 1 == t.size()) break;
    const double h = t[i + 1] - t[i];
    if (hold == InputHold::kZero) {
      if (std::fabs(h - lastH) > 1e-10 * h)
        z = &cached(zoh, h, [&](double step) { return c2dZoh(sys, step); });
      next.noalias() = z->a * x;
      next += z->b.col(0) * u[i];
    } else {
      if (std::fabs(h - lastH) > 1e-10 * h)
        f = &cached(foh, h, [&](double step) { return fohStep(sys, step); });
      next.noalias() = f->phi * x;
      next += f->g0.col(0) * u[i] + f->g1.col(0) * (u[i + 1] - u[i]);
    }
    if (std::fabs(h - lastH) > 1e-10 * h) lastH = h;
    x.swap(next);
  }
  return r;
}

TimeResponse simulate(const DiscreteStateSpace& sys, const std::vector<double>& u,
                      const Eigen::VectorXd& x0) {
  StateSpace{sys.a, sys.b, sys.c, sys.d}.validate();
  if (!(sys.ts > 0)) throw std::invalid_argument("simulate: the discrete model needs ts > 0");
  if (sys.b.cols() != 1) throw std::invalid_argument("simulate: the model must have one input");
  Eigen::VectorXd x = x0.size() ? x0 : Eigen::VectorXd::Zero(sys.a.rows());
  if (x.size() != sys.a.rows()) throw std::invalid_argument("simulate: x0 has the wrong size");
  TimeResponse r;
  r.u = u;
  r.y.assign(static_cast<size_t>(sys.c.rows()), std::vector<double>(u.size()));
  Eigen::VectorXd uk(1);
  for (size_t k = 0; k < u.size(); ++k) {
    r.t.push_back(static_cast<double>(k) * sys.ts);
    uk(0) = u[k];
    const Eigen::VectorXd y = sys.c * x + sys.d * uk;
    for (Eigen::Index j = 0; j < y.size(); ++j) r.y[static_cast<size_t>(j)][k] = y(j);
    x = sys.a * x + sys.b * uk;
  }
  return r;
}

TimeResponse simulate(const TransferFunction& g, const std::vector<double>& t,
                      const std::vector<double>& u, InputHold hold) {
  g.validate();
  if (g.isDiscrete()) {
    if (!t.empty() && t.size() != u.size()) {
      throw std::invalid_argument("simulate: t and u differ in length");
    }
    return simulate(toDiscreteStateSpace(g), u);
  }
  return simulate(toStateSpace(g), t, u, hold);
}

TimeResponse stepResponse(const TransferFunction& g, double tEnd, double dt, double amplitude) {
  g.validate();
  if (!(tEnd > 0) || !std::isfinite(tEnd)) {
    throw std::invalid_argument("step: the final time must be positive");
  }
  if (g.isDiscrete()) {
    const auto n = static_cast<size_t>(std::floor(tEnd / g.ts + 1e-9)) + 1;
    return simulate(toDiscreteStateSpace(g), std::vector<double>(n, amplitude));
  }
  if (dt == 0) dt = tEnd / 2000;
  const std::vector<double> t = timeGrid(tEnd, dt);
  return simulate(toStateSpace(g), t, std::vector<double>(t.size(), amplitude), InputHold::kZero);
}

StateSpace unityFeedback(const StateSpace& plant, const StateSpace& controller) {
  plant.validate();
  controller.validate();
  if (plant.inputs() != 1 || plant.outputs() != 1 || controller.inputs() != 1 ||
      controller.outputs() != 1) {
    throw std::invalid_argument("feedback: plant and controller must be SISO");
  }
  const double dp = plant.d(0, 0), dc = controller.d(0, 0);
  const double w = 1 + dc * dp;
  if (w == 0) throw std::invalid_argument("feedback: the loop is not well posed (1 + Dc Dp = 0)");
  // u = (Cc xc + Dc (r - Cp xp)) / (1 + Dc Dp), y = Cp xp + Dp u, e = r - y.
  const auto np = plant.states(), nc = controller.states();
  Eigen::MatrixXd uX(1, np + nc);
  uX << -dc * plant.c / w, controller.c / w;
  const double uR = dc / w;
  Eigen::MatrixXd yX(1, np + nc);
  yX << plant.c, Eigen::MatrixXd::Zero(1, nc);
  yX += dp * uX;
  const double yR = dp * uR;
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(np + nc, np + nc);
  s.a.topRows(np) = plant.b * uX;
  s.a.topLeftCorner(np, np) += plant.a;
  s.a.bottomRows(nc) = -controller.b * yX;
  s.a.bottomRightCorner(nc, nc) += controller.a;
  s.b = Eigen::MatrixXd::Zero(np + nc, 1);
  s.b.topRows(np) = plant.b * uR;
  s.b.bottomRows(nc) = controller.b * (1 - yR);
  s.c.resize(2, np + nc);
  s.c << yX, uX;
  s.d.resize(2, 1);
  s.d << yR, uR;
  return s;
}

}  // namespace lti
}  // namespace lazo
