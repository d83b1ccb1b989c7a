#pragma once
/// The seed's plant (001): two RC stages in cascade, u on R1, y across C2.
///   C1 dv1/dt = (u - v1)/R1 - (v1 - v2)/R2,   C2 dv2/dt = (v1 - v2)/R2,   y = v2
///   H(s) = 1 / (R1 R2 C1 C2 s^2 + (R1 C1 + R1 C2 + R2 C2) s + 1)
#include <Eigen/Dense>
#include <vector>

#include "host/lti/state_space.hpp"

namespace lazo {
namespace plant {

struct RcLadder {
  double r1 = 9960;     ///< Ohm (seed's measured value)
  double r2 = 9860;     ///< Ohm
  double c1 = 94.5e-6;  ///< F
  double c2 = 94.7e-6;  ///< F

  /// Throws std::invalid_argument naming the component that is not positive and finite.
  void validate() const;
  /// x = [v1, v2] (V), u = input voltage (V), y = v2 (V).
  lti::StateSpace model() const;
  /// Denominator coefficients {s^2, s, 1} of H(s).
  Eigen::Vector3d denominator() const;
};

/// The same four parts, exactly.
inline bool operator==(const RcLadder& a, const RcLadder& b) {
  return a.r1 == b.r1 && a.r2 == b.r2 && a.c1 == b.c1 && a.c2 == b.c2;
}

/// The RC ladder whose H(s) has the denominator a s^2 + b s + 1 (two real, distinct poles:
/// b^2 > 4 a, a, b > 0), with R1 = r1 and equal stage time constants, R1 C1 = R2 C2 = sqrt(a),
/// which leaves R1 C2 = b - 2 sqrt(a) > 0. Every such denominator has one: the ladder's inner node
/// is then a model state, not necessarily the circuit's. Throws std::invalid_argument otherwise.
RcLadder ladderWithDenominator(double a, double b, double r1 = 10e3);

/// The plant from time `from` (s) on: its model and a voltage added to its input (an offset
/// after the PWM). A disturbance (plant/disturbances.hpp) starts a new segment.
struct PlantSegment {
  double from = 0;
  lti::StateSpace model;
  double inputOffset = 0;  ///< V
};

/// The plant over a run: segments in time order, the first from 0. One model, unchanged:
/// converts from it.
struct PlantSchedule {
  std::vector<PlantSegment> segments;
  PlantSchedule() = default;
  PlantSchedule(const lti::StateSpace& model) : segments{{0.0, model, 0.0}} {}  // NOLINT
  /// The model in force at the start.
  const lti::StateSpace& initial() const { return segments.front().model; }
};

/// The plant integrated exactly for piecewise-constant inputs (no fixed-step integration). It
/// keeps its own clock (the sum of the steps, from 0) and switches to the schedule's next segment
/// exactly at its time, within a step; the state (the capacitor voltages) carries over.
class PlantSimulator {
 public:
  explicit PlantSimulator(const PlantSchedule& schedule);
  /// Holds input u (V) for dt (s).
  void advance(double dt, double u);
  double output() const;
  const Eigen::VectorXd& state() const { return x_; }
  void setState(const Eigen::VectorXd& x);
  double time() const { return t_; }

 private:
  std::vector<PlantSegment> segments_;
  std::vector<lti::ZohPropagator> propagators_;  // one for each segment
  size_t segment_ = 0;
  double t_ = 0;
  Eigen::VectorXd x_;
  Eigen::VectorXd u_;
};

}  // namespace plant
}  // namespace lazo
