#include "host/lti/state_space.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace lazo {
namespace lti {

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
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = sys.a * ts;
  augmented.topRightCorner(n, m) = sys.b * ts;
  const Eigen::MatrixXd phi = augmented.exp();
  return {phi.topLeftCorner(n, n), phi.topRightCorner(n, m), sys.c, sys.d, ts};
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
  x = it->second.a * x + it->second.b * u;
}

}  // namespace lti
}  // namespace lazo
