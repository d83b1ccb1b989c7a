#pragma once
/// Time-domain engines for the seed-000 case studies: explicit Euler with a given step (what the
/// seed's MATLAB scripts do, x(k+1) = x(k) + h dx/dt(k)) and the exact response to
/// piecewise-constant inputs (ZOH, lti::ZohPropagator), plus Euler's stability bound and the
/// seed's step-size rule.
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "host/lti/state_space.hpp"

namespace lazo {
namespace cases {

/// Eigenvalues of A (1/s), sorted by real part, most negative first.
std::vector<std::complex<double>> poles(const Eigen::MatrixXd& a);

/// Largest step (s) for which explicit Euler decays: |1 + h p| < 1 for every pole p with
/// Re p < 0, i.e. h < -2 Re p / |p|^2 (= 2 / |p| for a real pole). Poles with Re p >= 0 (an
/// angle's integrator, an unstable plant) impose no bound and are ignored; +inf when no pole
/// decays.
double eulerStabilityBound(const Eigen::MatrixXd& a);

struct EulerStepCheck {
  double h = 0;      ///< s
  double bound = 0;  ///< s, eulerStabilityBound
  bool stable = true;
  std::string warning;  ///< empty when stable
};
/// Compares h with the bound; the warning names the pole that limits it.
EulerStepCheck checkEulerStep(const Eigen::MatrixXd& a, double h);

/// The seed's rule (item 1): h = 2 pi / (100 wd), wd the largest |Im p|. The seed defines it for
/// complex poles only; for real poles lazo applies the same rule to |p| of the fastest pole
/// (complex == false then) and says so.
struct StepRule {
  double h = 0;      ///< s
  double omega = 0;  ///< rad/s: wd, or |p| of the fastest real pole
  bool complex = false;
};
StepRule seedStepRule(const Eigen::MatrixXd& a);

/// A piecewise-constant input: values[i] holds on [times[i], times[i + 1]); values[0] also
/// before times[0].
struct PiecewiseInput {
  std::vector<double> times;            ///< s, increasing
  std::vector<Eigen::VectorXd> values;  ///< one per time
  Eigen::VectorXd at(double t) const;
};

/// 0 before tStart, then +amplitude, changing sign every period until duration (item 1: tStart
/// 0, period 10 ms; item 2: tStart 10 ms, period 50 ms).
PiecewiseInput alternatingSteps(double amplitude, double tStart, double period, double duration);

struct Trajectory {
  std::vector<double> t;           ///< s
  std::vector<Eigen::VectorXd> x;  ///< states at t
  std::vector<Eigen::VectorXd> y;  ///< outputs C x + D u at t
  std::vector<Eigen::VectorXd> u;  ///< input held from t
};

/// Explicit Euler from x = 0 with step h over [0, duration]: the input is sampled at each grid
/// time and held over the step, as the seed's scripts do. Throws std::invalid_argument for
/// h <= 0.
Trajectory simulateEuler(const lti::StateSpace& sys, const PiecewiseInput& input, double h,
                         double duration);

/// The exact response from x = 0 at the given times (the input's own switching instants are
/// honoured between samples).
Trajectory simulateExact(const lti::StateSpace& sys, const PiecewiseInput& input,
                         const std::vector<double>& times);

}  // namespace cases
}  // namespace lazo
