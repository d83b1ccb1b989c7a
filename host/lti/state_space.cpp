#include "host/lti/state_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace lazo {
namespace lti {

namespace {

// A diagonal D (powers of two) such that D^-1 A D has rows and columns of like norms (Parlett and
// Reinsch's balancing, as LAPACK's gebal without permutations).
Eigen::VectorXd balancingScale(const Eigen::MatrixXd& a) {
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd m = a;
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  bool changed = true;
  for (int sweep = 0; changed && sweep < 100; ++sweep) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0, r = 0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::fabs(m(j, i));
        r += std::fabs(m(i, j));
      }
      if (c == 0 || r == 0) continue;
      const double sum = c + r;
      double f = 1;
      while (c < r / 2) c *= 2, r /= 2, f *= 2;
      while (c >= r * 2) c /= 2, r *= 2, f /= 2;
      if (c + r < 0.95 * sum) {
        changed = true;
        d(i) *= f;
        m.row(i) /= f;
        m.col(i) *= f;
      }
    }
  }
  return d;
}

// Whether A's nonzero entries span so many decades that exp() would lose the small ones: the
// companion form of a plant far faster than the sample period (1 Ohm and 1 pF: 1e24 beside 1).
bool needsBalancing(const Eigen::MatrixXd& a) {
  double lo = INFINITY, hi = 0;
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    const double v = std::fabs(a.data()[k]);
    if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  return hi > 1e6 * lo;
}

}  // namespace

void StateSpace::validate() const {
  const auto n = a.rows();
  if (a.cols() != n) throw std::invalid_argument("state space: A must be square");
  if (b.rows() != n) throw std::invalid_argument("state space: B must have as many rows as A");
  if (c.cols() != n) throw std::invalid_argument("state space: C must have as many columns as A");
  if (d.rows() != c.rows() || d.cols() != b.cols()) {
    throw std::invalid_argument("state space: D must be outputs x inputs");
  }
  if (!a.allFinite() || !b.allFinite() || !c.allFinite() || !d.allFinite()) {
    throw std::invalid_argument("state space: A, B, C and D must be finite");
  }
}

DiscreteStateSpace c2dZoh(const StateSpace& sys, double ts) {
  if (!(ts > 0) || !std::isfinite(ts)) {
    throw std::invalid_argument("c2d: the sample period must be positive, got " +
                                std::to_string(ts));
  }
  sys.validate();
  const auto n = sys.states();
  const auto m = sys.inputs();
  // Only models that need it are balanced, so that every other result stays as it was to the bit.
  const Eigen::VectorXd d =
      needsBalancing(sys.a) ? balancingScale(sys.a) : Eigen::VectorXd::Ones(n);
  const Eigen::MatrixXd a = d.cwiseInverse().asDiagonal() * sys.a * d.asDiagonal();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = a * ts;
  augmented.topRightCorner(n, m) = d.cwiseInverse().asDiagonal() * sys.b * ts;
  const Eigen::MatrixXd phi = augmented.exp();
  return {d.asDiagonal() * phi.topLeftCorner(n, n) * d.cwiseInverse().asDiagonal(),
          d.asDiagonal() * phi.topRightCorner(n, m), sys.c, sys.d, ts};
}

ZohPropagator::ZohPropagator(StateSpace sys) : sys_(std::move(sys)) {
  sys_.validate();
}

void ZohPropagator::advance(Eigen::VectorXd& x, const Eigen::VectorXd& u, double dt) {
  if (dt == 0) return;
  if (dt < 0) throw std::invalid_argument("propagator: negative step");
  const long long key = std::llround(dt * 1e12);
  if (key == 0) {  // below the cache's resolution: exact, not cached
    const DiscreteStateSpace d = c2dZoh(sys_, dt);
    x = d.a * x + d.b * u;
    return;
  }
  auto it = cache_.find(key);
  if (it == cache_.end()) {
    if (cache_.size() > 4096) cache_.clear();  // an unbounded variety of steps: start over
    it = cache_.emplace(key, c2dZoh(sys_, double(key) * 1e-12)).first;
  }
  // Into a kept buffer: the expression's temporary was an allocation a step (most of a design's
  // closed-loop runs).
  next_.noalias() = it->second.a * x;
  next_.noalias() += it->second.b * u;
  x.swap(next_);
}

}  // namespace lti
}  // namespace lazo
