#pragma once
/// The time-optimal bound of a set-point edge under input limits: the shortest 2 % settling time
/// any input sequence could reach, when the input is applied as a zero-order hold of period ts and
/// stays within [uMin, uMax]. A linear-programming feasibility problem over the held inputs
/// (GLPK), with bisection on the settling time; no controller can settle faster.
#include <Eigen/Dense>
#include <vector>

#include "firmware/core/board.hpp"
#include "host/lti/state_space.hpp"

namespace lazo {
namespace control {

struct TimeOptimalOptions {
  double uMin = 0;                    ///< V, lower input limit (UNO PWM: 0 V)
  double uMax = 5;                    ///< V, upper input limit (UNO PWM: 5 V)
  double ts = board::kSamplePeriodS;  ///< s, hold period of the input (firmware sample period), > 0
  double checkStep = 0.01;            ///< s, the band is checked every checkStep from T on, > 0
  double band = 0.02;                 ///< fraction: |y - y1| <= band |y1| from T on, in (0, 1)
  /// s; the inputs are free over [0, horizon), then the input is the equilibrium input of y1 and
  /// the state must be the equilibrium state of y1 at the horizon (the output is y1 exactly
  /// forever after). 0: automatic, at least 6 s and at least the settling time found + 2 s
  /// (lengthened until that holds), so that the terminal condition does not bind.
  double horizon = 0;
};

struct TimeOptimalResult {
  double settlingTime = 0;     ///< s, the smallest check instant T from which the band can hold
  double horizon = 0;          ///< s, the horizon used
  std::vector<double> inputs;  ///< V, one held input per ts: a feasible sequence for T
  Eigen::VectorXd x0, x1;      ///< equilibrium states of y0 and y1
  double u0 = 0, u1 = 0;       ///< V, their equilibrium inputs
  int lpSolves = 0;            ///< linear programs solved (bisection steps)
};

/// Equilibrium of a continuous SISO plant for output y: the input u = y / G(0) and the state
/// x = -A^-1 B u. Throws std::invalid_argument when A is singular or G(0) = 0.
void equilibrium(const lti::StateSpace& plant, double y, Eigen::VectorXd& x, double& u);

/// Minimum 2 % settling time of the edge from the plant at rest with output y0 to the target y1
/// (V), starting at t = 0 with the first held input. Exact (the plant is integrated exactly on
/// the check grid). Throws std::invalid_argument for a plant that is not SISO and stable with a
/// non-zero DC gain, for y1 = 0 (no band), for equilibrium inputs outside [uMin, uMax], or for
/// bad options; std::runtime_error when GLPK fails.
TimeOptimalResult minimumSettlingTime(const lti::StateSpace& plant, double y0, double y1,
                                      const TimeOptimalOptions& options = TimeOptimalOptions());

/// GLPK keeps an environment per thread, made at the thread's first solve and freed only here: a
/// thread other than main's that computed bounds calls this before it ends (its memory leaks
/// otherwise). No GLPK object of the thread may be alive then.
void releaseThreadSolver();

}  // namespace control
}  // namespace lazo
