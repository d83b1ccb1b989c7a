#pragma once
/// Linear time-invariant models in state space: dx/dt = A x + B u, y = C x + D u (continuous) or
/// x[k+1] = A x[k] + B u[k] (discrete, sample period ts). The one LTI implementation of lazo.
#include <Eigen/Dense>
#include <map>

namespace lazo {
namespace lti {

struct StateSpace {
  Eigen::MatrixXd a, b, c, d;

  Eigen::Index states() const { return a.rows(); }
  Eigen::Index inputs() const { return b.cols(); }
  Eigen::Index outputs() const { return c.rows(); }
  /// Throws std::invalid_argument naming the mismatch when the shapes disagree or a value is
  /// not finite.
  void validate() const;
};

struct DiscreteStateSpace {
  Eigen::MatrixXd a, b, c, d;
  double ts = 0;  ///< sample period, s
};

/// Zero-order-hold discretisation: expm([[A, B], [0, 0]] ts) gives Ad and Bd (valid for singular
/// A). Throws std::invalid_argument for ts <= 0 or not finite.
DiscreteStateSpace c2dZoh(const StateSpace& sys, double ts);

/// Exact response to piecewise-constant inputs over steps of arbitrary length. Keeps the
/// discretisation of each step length it has seen (to the picosecond, so that lengths computed
/// as differences of grid times share one entry), since a PWM waveform repeats a few lengths.
class ZohPropagator {
 public:
  explicit ZohPropagator(StateSpace sys);
  /// x <- x(t + dt) for the input u held over dt >= 0.
  void advance(Eigen::VectorXd& x, const Eigen::VectorXd& u, double dt);
  const StateSpace& system() const { return sys_; }

 private:
  StateSpace sys_;
  std::map<long long, DiscreteStateSpace> cache_;  // by step length in picoseconds
  Eigen::VectorXd next_;                           // the next state, before it is swapped in
};

}  // namespace lti
}  // namespace lazo
