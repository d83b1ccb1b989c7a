#pragma once
/// Time responses: continuous (exact for inputs held or linearly interpolated between samples),
/// discrete, and hybrid (continuous plant, discrete controller with output limits, the plant
/// integrated exactly between samples and sampled densely for plotting).
#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <vector>

#include "host/lti/state_space.hpp"
#include "host/lti/transfer_function.hpp"

namespace lazo {
namespace lti {

/// How a sampled input is interpolated between its samples.
enum class InputHold {
  kZero,    ///< u(t) = u[i] on [t[i], t[i+1])  (exact for steps and PWM-like signals)
  kLinear,  ///< straight line between samples (MATLAB lsim's default for smooth signals)
};

struct TimeResponse {
  std::vector<double> t;               ///< s
  std::vector<double> u;               ///< input at t
  std::vector<std::vector<double>> y;  ///< y[output][sample]
  const std::vector<double>& output(size_t i = 0) const { return y.at(i); }
};

/// Response of a continuous model to u sampled at increasing times t (any spacing), from x0
/// (zero when empty). Exact for the chosen hold. Throws std::invalid_argument for mismatched
/// sizes or a non-increasing time.
TimeResponse simulate(const StateSpace& sys, const std::vector<double>& t,
                      const std::vector<double>& u, InputHold hold = InputHold::kLinear,
                      const Eigen::VectorXd& x0 = Eigen::VectorXd());
/// Response of a discrete model to u[k] (t = k ts), from x0.
TimeResponse simulate(const DiscreteStateSpace& sys, const std::vector<double>& u,
                      const Eigen::VectorXd& x0 = Eigen::VectorXd());
/// Either of the above for a TF. For a discrete TF u[k] is taken at t = k ts, and t, when not
/// empty, must have u's length (its values are replaced by k ts).
TimeResponse simulate(const TransferFunction& g, const std::vector<double>& t,
                      const std::vector<double>& u, InputHold hold = InputHold::kLinear);
/// Step of the given amplitude applied at t = 0: continuous on a uniform grid of spacing dt up to
/// tEnd (dt = tEnd / 2000 when 0), discrete at k ts up to tEnd.
TimeResponse stepResponse(const TransferFunction& g, double tEnd, double dt = 0,
                          double amplitude = 1);

/// A uniform grid 0, dt, ..., up to and including tEnd (last point exactly tEnd when tEnd is a
/// multiple of dt within rounding).
std::vector<double> timeGrid(double tEnd, double dt);

/// What the controller remembers as its past outputs when the actuator saturates.
enum class Windup {
  kStoreUnclamped,  ///< the seed's firmware: u(k-1) kept before clamping (integrator windup)
  kStoreClamped,    ///< u(k-1) kept after clamping (anti-windup by clamping the state)
};

/// C(z) = (b0 + b1 z^-1 + ...)/(1 + a1 z^-1 + ...) as a difference equation
///   u(k) = b0 e(k) + b1 e(k-1) + ... - a1 u(k-1) - ...,  applied u = clamp(u(k), uMin, uMax).
/// For the PI K (z - z0)/(z - 1) this is u(k) = u(k-1) + K e(k) - K z0 e(k-1) (seed eq. 36).
class DiscreteController {
 public:
  /// Throws std::invalid_argument for a continuous or improper C(z) or uMin > uMax.
  DiscreteController(const TransferFunction& cz, double uMin, double uMax, Windup windup);
  /// One sample: error in (V), applied (clamped) command out (V).
  double step(double e);
  /// The unclamped value computed at the last step.
  double lastRequested() const { return requested_; }
  void reset();

 private:
  Eigen::VectorXd b_, a_;  // b_(i) multiplies e(k-i); a_(i) multiplies u(k-i), a_(0) = 1
  Eigen::VectorXd e_, u_;  // past errors and outputs, newest first
  double uMin_, uMax_;
  Windup windup_;
  double requested_ = 0;
};

struct HybridOptions {
  double tEnd = 10;  ///< s; the controller runs at k ts for k ts < tEnd
  double uMin = -std::numeric_limits<double>::infinity();  ///< actuator limits, V
  double uMax = std::numeric_limits<double>::infinity();
  Windup windup = Windup::kStoreUnclamped;
  int substeps = 100;  ///< dense output points per sample period (>= 1)
};

struct HybridResponse {
  /// Dense: plant output, reference and applied input at t (the input is held from t on).
  std::vector<double> t, y, r, u;
  /// At the sample instants: the sampled output, reference, error, applied and requested input.
  std::vector<double> tk, yk, rk, ek, uk, ukRequested;
};

/// Continuous SISO plant under the discrete controller (sample period cz.ts): at t = k ts the
/// output is sampled, u(k) computed and applied at once (no computation delay), and held to
/// (k+1) ts (zero-order hold, integrated exactly). Reference r(t) is sampled at k ts.
HybridResponse simulateHybrid(const StateSpace& plant, const TransferFunction& cz,
                              const std::function<double(double)>& reference,
                              const HybridOptions& options,
                              const Eigen::VectorXd& x0 = Eigen::VectorXd());

/// Negative unity feedback of a SISO plant and controller in state space, states [plant;
/// controller], input r, outputs [y; u]. Throws std::invalid_argument when 1 + Dc Dp = 0.
StateSpace unityFeedback(const StateSpace& plant, const StateSpace& controller);

}  // namespace lti
}  // namespace lazo
