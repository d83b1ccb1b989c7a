#pragma once
/// Stability margins of the sampled loop as the firmware closes it: the plant sampled with a
/// zero-order hold and the actuation delay (the PWM takes its new duty board::kActuationDelayUs
/// after the sampling instant), the controller from y to u as a discrete state space, the loop
/// broken at the plant input. Evaluated on the unit circle from the matrices (no polynomial
/// form, which loses digits for poles near z = 1), the crossovers bracketed on a dense grid and
/// refined by bisection.
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "host/control/state_feedback.hpp"
#include "host/lti/state_space.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace control {

/// x[k+1] = a x[k] + b y[k], u[k] = c x[k] + d y[k] (u and y in V; the feedback's sign inside).
struct DiscreteController {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;
  double d = 0;
};

/// The PI u(k) = u(k-1) + K e(k) - K z0 e(k-1), e = r - y, with r = 0.
DiscreteController piController(double gain, double zero);
/// The observer-based law with the current estimator (state_feedback.hpp), with r = 0: the
/// prediction takes the u it computes.
DiscreteController stateFeedbackController(const StateFeedbackDesign& design);

struct LoopMargins {
  std::optional<double> phaseMarginDeg;  ///< at the gain crossover with the least; empty: none
  std::optional<double> gainMarginDb;    ///< at the phase crossover with the least; empty: inf
  std::optional<double> delayMarginS;    ///< least phase margin / crossover over the crossovers
  double gainCrossover = 0;              ///< rad/s, of the phase margin (0: none)
  double phaseCrossover = 0;             ///< rad/s, of the gain margin (0: none)
  double peakSensitivity = 0;            ///< max |1 / (1 + L)| on the unit circle
  double noiseGain = 0;                  ///< |u / y| at the Nyquist frequency, V/V
  bool stable = false;                   ///< every closed-loop pole inside the unit circle
};

/// The margins of `controller` closing the loop around `plant` (continuous SISO, V/V) sampled at
/// ts with the actuation delay (0 <= delay < ts). Throws std::invalid_argument otherwise.
LoopMargins loopMargins(const lti::StateSpace& plant, double ts, double delay,
                        const DiscreteController& controller);

/// The nominal plant's margins and the worst of the 2^4 corners of +-tolerance (toleranceCorners):
/// each figure's worst over the corners, and which corner gave it.
struct RobustMargins {
  LoopMargins nominal;
  LoopMargins worst;
  int worstPhaseCorner = -1, worstGainCorner = -1, worstDelayCorner = -1;
  bool allStable = false;
};
RobustMargins robustMargins(const plant::RcLadder& nominal, double tolerance, double ts,
                            double delay, const DiscreteController& controller);

/// The figures `lazo design` prints for a controller on its plant: with the firmware's actuation
/// delay, the corners of +-20 % when the plant is a ladder (else the nominal model only); empty
/// when the sample period is no longer than the delay.
std::optional<RobustMargins> designMargins(const std::optional<plant::RcLadder>& ladder,
                                           const lti::StateSpace& model, double ts,
                                           const DiscreteController& controller);

/// The house's floor: 45 deg of phase, 6 dB of gain, 2 samples of delay. The figures below it,
/// named (e.g. "phase margin 38.2 deg < 45 deg"); empty: none.
std::vector<std::string> marginShortfalls(const LoopMargins& m, double ts);

}  // namespace control
}  // namespace lazo
