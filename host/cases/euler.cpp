#include "host/cases/euler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "host/lti/eigenvalues.hpp"

namespace lazo {
namespace cases {

std::vector<std::complex<double>> poles(const Eigen::MatrixXd& a) {
  if (a.rows() != a.cols() || a.rows() == 0) {
    throw std::invalid_argument("poles: A must be square and non-empty");
  }
  const Eigen::VectorXcd ev = lti::eigenvalues(a);
  std::vector<std::complex<double>> p(ev.data(), ev.data() + ev.size());
  std::sort(p.begin(), p.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return p;
}

double eulerStabilityBound(const Eigen::MatrixXd& a) {
  double bound = std::numeric_limits<double>::infinity();
  for (const auto& p : poles(a)) {
    // A pole at the origin is an eigenvalue numerically near zero; Euler keeps it at 1 exactly
    // for any h, so it sets no limit.
    if (p.real() < -1e-12 * std::max(1.0, std::abs(p))) {
      bound = std::min(bound, -2 * p.real() / std::norm(p));
    }
  }
  return bound;
}

EulerStepCheck checkEulerStep(const Eigen::MatrixXd& a, double h) {
  EulerStepCheck c;
  c.h = h;
  c.bound = eulerStabilityBound(a);
  c.stable = h < c.bound;
  if (!c.stable) {
    std::complex<double> limiting;
    for (const auto& p : poles(a)) {
      if (p.real() < 0 && std::abs(-2 * p.real() / std::norm(p) - c.bound) <= 1e-9 * c.bound) {
        limiting = p;
      }
    }
    std::ostringstream m;
    m.precision(4);
    m << "warning: Euler step h = " << h << " s exceeds the stability bound " << c.bound
      << " s set by the pole " << limiting.real();
    if (limiting.imag() != 0)
      m << (limiting.imag() > 0 ? " + j" : " - j") << std::abs(limiting.imag());
    m << " 1/s (|1 + h p| = " << std::abs(1.0 + h * limiting)
      << " >= 1): the simulation grows without bound";
    c.warning = m.str();
  }
  return c;
}

StepRule seedStepRule(const Eigen::MatrixXd& a) {
  StepRule r;
  double fastest = 0;
  for (const auto& p : poles(a)) {
    if (std::abs(p.imag()) > 1e-12 * std::max(1.0, std::abs(p))) {
      r.complex = true;
      r.omega = std::max(r.omega, std::abs(p.imag()));
    }
    fastest = std::max(fastest, std::abs(p));
  }
  if (!r.complex) r.omega = fastest;
  if (!(r.omega > 0)) throw std::invalid_argument("step rule: all poles are at the origin");
  r.h = 2 * M_PI / (100 * r.omega);
  return r;
}

Eigen::VectorXd PiecewiseInput::at(double t) const {
  if (values.empty() || values.size() != times.size()) {
    throw std::invalid_argument("input: times and values must have the same, non-zero length");
  }
  auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t i = it == times.begin() ? 0 : static_cast<std::size_t>(it - times.begin()) - 1;
  return values[i];
}

PiecewiseInput alternatingSteps(double amplitude, double tStart, double period, double duration) {
  if (!(period > 0) || !(duration > 0)) {
    throw std::invalid_argument("alternating steps: period and duration must be positive");
  }
  PiecewiseInput in;
  auto value = [](double v) { return Eigen::VectorXd::Constant(1, v); };
  if (tStart > 0) {
    in.times.push_back(0);
    in.values.push_back(value(0));
  }
  double sign = 1;
  // Switching instants are computed as tStart + n period, not accumulated, so that they stay on
  // the seed's round numbers.
  for (int n = 0; tStart + n * period < duration; ++n, sign = -sign) {
    in.times.push_back(tStart + n * period);
    in.values.push_back(value(sign * amplitude));
  }
  return in;
}

namespace {

Eigen::VectorXd outputOf(const lti::StateSpace& sys, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& u) {
  return sys.c * x + sys.d * u;
}

}  // namespace

Trajectory simulateEuler(const lti::StateSpace& sys, const PiecewiseInput& input, double h,
                         double duration) {
  sys.validate();
  if (!(h > 0) || !std::isfinite(h)) {
    throw std::invalid_argument("Euler: the step must be positive and finite");
  }
  const auto steps = static_cast<long>(std::floor(duration / h + 1e-9));
  Trajectory tr;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.states());
  for (long k = 0; k <= steps; ++k) {
    const double t = k * h;
    const Eigen::VectorXd u = input.at(t);
    tr.t.push_back(t);
    tr.x.push_back(x);
    tr.y.push_back(outputOf(sys, x, u));
    tr.u.push_back(u);
    x += h * (sys.a * x + sys.b * u);
  }
  return tr;
}

Trajectory simulateExact(const lti::StateSpace& sys, const PiecewiseInput& input,
                         const std::vector<double>& times) {
  lti::ZohPropagator propagator(sys);
  Trajectory tr;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.states());
  double now = times.empty() ? 0 : std::min(0.0, times.front());
  for (double t : times) {
    if (t < now) throw std::invalid_argument("exact simulation: times must increase");
    // Advance through every switching instant between now and t with the input that holds
    // there.
    auto it = std::upper_bound(input.times.begin(), input.times.end(), now);
    for (; it != input.times.end() && *it < t; ++it) {
      propagator.advance(x, input.at(now), *it - now);
      now = *it;
    }
    propagator.advance(x, input.at(now), t - now);
    now = t;
    const Eigen::VectorXd u = input.at(t);
    tr.t.push_back(t);
    tr.x.push_back(x);
    tr.y.push_back(outputOf(sys, x, u));
    tr.u.push_back(u);
  }
  return tr;
}

}  // namespace cases
}  // namespace lazo
