#pragma once
/// Time responses: continuous (exact for inputs held or linearly interpolated between samples)
/// and discrete. A sampled law in closed loop with a continuous plant is the experiment's
/// (host/control/experiment.hpp); the firmware's own core in closed loop is the host-native run
/// (host/sim/host_run.hpp).
#include <Eigen/Dense>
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

/// Negative unity feedback of a SISO plant and controller in state space, states [plant;
/// controller], input r, outputs [y; u]. Throws std::invalid_argument when 1 + Dc Dp = 0.
StateSpace unityFeedback(const StateSpace& plant, const StateSpace& controller);

}  // namespace lti
}  // namespace lazo
