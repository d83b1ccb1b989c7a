#pragma once
/// The lab's experiment in closed loop: a sampled controller against the exact plant
/// (plant::PlantSimulator) on the firmware's square wave, with the UNO's converters, its
/// actuation delay and ADC noise as options, and per-edge metrics next to the time-optimal bound.
#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "firmware/core/board.hpp"
#include "firmware/core/difference_equation.hpp"
#include "host/control/state_feedback.hpp"
#include "host/control/time_optimal.hpp"
#include "host/lti/state_space.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace control {

/// How the requested input becomes the voltage the plant sees (its mean over a PWM period).
enum class PwmModel {
  kIdeal,    ///< the clamped value itself
  kNearest,  ///< the UNO PWM level nearest to it: 0 V, 5 (n+1)/256 V for n = 1..254, 5 V
  kSeed,     ///< the seed's n = (int)(u 255 / 5) on the same levels (the PI firmware)
};

struct ExperimentOptions {
  double duration = 36;  ///< s, at least three periods so that the edges after the first are steady
  double ts = board::kSamplePeriodS;  ///< s, sample period
  double high = 3.5;          ///< V, the square wave starts here (firmware: 3.5 V first, for 6 s)
  double low = 1.0;           ///< V
  double halfPeriod = 6;      ///< s
  double uMin = 0, uMax = 5;  ///< V, actuator limits
  /// s from the sampling instant to the new PWM duty (the UNO's mean, board::kActuationDelayUs:
  /// the ADC conversions plus half a PWM period); the previous input holds until then.
  double actuationDelay = 0;
  bool adcQuantisation = false;  ///< code = floor(V 1024 / 5) clamped to 0..1023
  /// With quantisation, the law sees (code + 0.5) 5/1024 V (unbiased) instead of code 5/1024 V.
  bool adcMidpoint = true;
  double noiseLsb = 0;  ///< rms Gaussian noise added before the ADC, in LSB (5/1024 V)
  /// Conversions averaged per sample (a burst at the sampling instant, the noise independent
  /// from one conversion to the next); with quantisation the law sees the codes' mean rounded
  /// to a code, as the firmware (uno(): board::kOutputConversions). 1: a single conversion.
  int adcAverage = 1;
  uint64_t seed = 1;  ///< of the noise (mt19937_64, Box-Muller): runs repeat exactly
  PwmModel pwm = PwmModel::kIdeal;
  /// Initial plant state (V); empty: at rest at 0 V. The controller is initialised bumplessly
  /// from the first measured output and the input 0 V.
  Eigen::VectorXd x0;
  /// Points per sample period in the dense record (the settling on the bound's 10-ms grid).
  int denseSubsteps = 10;
  /// The square wave's per-edge metrics (ExperimentResult::edges); off for a step response that
  /// is measured otherwise (lazo design's PI), which then skips that work.
  bool measureEdges = true;
  /// The converters, delay and PWM levels of the UNO, as the firmware will run them.
  static ExperimentOptions uno(double noiseLsb = 0);
};

/// Range of a quantity over a run.
struct ValueRange {
  double min = 0, max = 0;
  bool seen = false;
  void add(double v);
};

/// What the state-feedback law held over a run (for the firmware's fixed-point formats), V.
struct LawRanges {
  std::vector<ValueRange> predicted;  ///< z^- per component
  std::vector<ValueRange> corrected;  ///< z^ per component
  ValueRange pTerm, uRequested, innovation;
};

/// An edge of the experiment: the one engine's figures (host/analysis/edges.hpp) on the true
/// output at the samples, and what the design needs beside (the dense settling, steady error,
/// bound).
struct EdgeMetrics {
  bool start = false;              ///< the run's first reference, from the initial output
  double time = 0;                 ///< s, the sample of the edge
  double from = 0;                 ///< V, the reference before (first edge: the initial output)
  double to = 0;                   ///< V, the reference after
  double finalValue = 0;           ///< V, true output at the last sample before the next edge
  std::optional<double> settling;  ///< the engine's settling; empty: never
  std::optional<double> settlingDense;  ///< the same on the dense grid (denseSubsteps)
  double overshootPercent = 0;          ///< the engine's: at the samples, % of |to - from|
  double steadyError = 0;        ///< V, to - mean true output over the last second of the edge
  double steadyErrorCounts = 0;  ///< the same in ADC counts (1024 / 5 per V)
  std::optional<double> bound;   ///< s, time-optimal bound of this edge (attachBounds)
  std::optional<double> ratio() const;       ///< settling / bound
  std::optional<double> ratioDense() const;  ///< settlingDense / bound
};

struct ExperimentResult {
  std::vector<double> t, r, y, yMeasured, uRequested, u;  ///< per sample (s, V); u applied
  std::vector<double> tDense, yDense;                     ///< the true output, dense
  std::vector<EdgeMetrics> edges;
  std::optional<LawRanges> ranges;  ///< state feedback only
};

/// Runs `controller` on `plant` (continuous SISO model, exact between input changes; a schedule
/// switches it, or adds an input offset, at given times: plant/disturbances.hpp). A half period
/// longer than the duration holds the reference at `high` throughout.
ExperimentResult runExperiment(SampledController& controller, const plant::PlantSchedule& plant,
                               const ExperimentOptions& options);
/// Runs the state-feedback law of `design` on `plant` (which may differ from design.plant) and
/// records the law's ranges.
ExperimentResult runExperiment(const StateFeedbackDesign& design, const plant::PlantSchedule& plant,
                               const ExperimentOptions& options);

/// How a loop held at a constant reference answers a disturbance from time `from` on (a run of
/// runExperiment whose plant schedule changes at `from`), on the true output at the samples.
struct Rejection {
  double peakError = 0;  ///< V, largest |y - r| from `from` on
  /// s from `from` to the first sample after which every sample is within 2 % of r (0: it never
  /// left the band); empty: the last sample is outside.
  std::optional<double> backInBand;
  std::optional<double> withinOneCount;  ///< the same within one ADC count (5/1024 V)
  double finalError = 0;                 ///< V, r - y at the last sample
};
Rejection rejection(const ExperimentResult& result, double from);

/// Bounds of a plant's edges, computed once per distinct (from, to).
class BoundTable {
 public:
  explicit BoundTable(lti::StateSpace plant, TimeOptimalOptions options = {});
  /// s; throws what minimumSettlingTime throws.
  double bound(double from, double to);

 private:
  lti::StateSpace plant_;
  TimeOptimalOptions options_;
  std::map<std::pair<double, double>, double> cache_;
};

/// Fills every edge's bound (from its own from/to; the first edge from the initial output).
void attachBounds(ExperimentResult& result, BoundTable& bounds);

/// The worst steady edges (all but the first) of each direction and the run's extremes.
struct ExperimentSummary {
  std::optional<EdgeMetrics> high, low;  ///< slowest steady rising / falling edge
  std::optional<double> worstRatio;      ///< largest settling / bound over every edge
  std::optional<double> worstRatioDense;
  double maxOvershootPercent = 0;   ///< every edge
  double maxSteadyErrorCounts = 0;  ///< |.|, every edge
  bool allSettled = true;           ///< every edge settled before the next one
};
ExperimentSummary summarise(const ExperimentResult& result);

/// The law's answer to a step of an input disturbance (the plant sees u + step from t = 0), at
/// rest at the reference before; ideal converters, no noise.
struct DisturbanceResponse {
  double peakError = 0;  ///< V, largest |y - r| at the samples
  /// s from the step to the first sample after which |y - r| stays within one ADC count
  /// (5/1024 V) until the horizon; empty: not within it.
  std::optional<double> withinOneCount;
  double finalError = 0;  ///< V, y - r at the horizon
};
DisturbanceResponse disturbanceStep(const StateFeedbackDesign& design, const lti::StateSpace& plant,
                                    double reference, double step, double horizon = 120);

/// The PI as the firmware runs it, u(k) = u(k-1) + K e(k) - K z e(k-1): the core's own
/// difference equation in double arithmetic, with its anti-windup policy (kNone: u(k-1) stored
/// before clamping, as the seed's firmware; the stored state bounded one output span beyond the
/// limits, as in the firmware). output() returns what the law asks for before the limits, as
/// every SampledController does; the run clamps it.
class PiLaw : public SampledController {
 public:
  PiLaw(double gain, double zero, double uMin, double uMax,
        core::AntiWindup policy = core::AntiWindup::kNone);
  /// From the taps of C(z) = (g0 z + g1) / (z - 1) (g0 may be 0: a pure integrator's delay).
  static PiLaw withTaps(double g0, double g1, double uMin, double uMax,
                        core::AntiWindup policy = core::AntiWindup::kNone);
  void initialise(double y, double u) override;
  double output(double r, double y) override;
  void update(double uApplied) override;

 private:
  struct Taps {
    double g0, g1;
  };
  PiLaw(Taps taps, double uMin, double uMax, core::AntiWindup policy);
  core::DifferenceEquation<core::RealArithmetic, 2> pi_;
  Taps taps_;
  core::AntiWindup policy_;
  double lastError_ = 0;
};

}  // namespace control
}  // namespace lazo
