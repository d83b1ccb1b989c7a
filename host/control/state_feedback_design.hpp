#pragma once
/// Designs of the state-feedback law for the RC ladder: from explicit weights, or a
/// robust tuning that searches the weights to bring every corner of the parts' tolerance box as
/// close as it can to that corner's own time-optimal bound, with the NOMINAL design applied to
/// each corner's plant, under ADC noise, with overshoot and steady error as constraints.
#include <functional>
#include <string>
#include <vector>

#include "host/control/experiment.hpp"
#include "host/control/state_feedback.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace control {

/// The 2^4 corners of +-tolerance (fraction) on R1, R2, C1, C2. Corner i has R1 high when bit 0
/// of i is set, R2 bit 1, C1 bit 2, C2 bit 3 (corner 15: every part high, the slowest plant).
std::vector<plant::RcLadder> toleranceCorners(const plant::RcLadder& nominal, double tolerance);

/// Weights from explicit values: r = 1, Q = diag(q1, q2), process noise diag(w1, w2, wd) (V^2),
/// v = the measurement noise of noiseLsb rms plus the ADC's quantisation (1/12 LSB^2), divided
/// by the conversions averaged, in V^2.
StateFeedbackWeights ladderWeights(double q1, double q2, double w1, double w2, double wd,
                                   double noiseLsb, int adcAverage = 1);

/// Q = diag(124, 8610), R = 1, W = diag(0.0275, 0.0583, 0.04) V^2, v for 1 LSB rms of noise:
/// the weights tuneRobust found before it ran the disturbances (Q, w1, w2; three digits), with
/// the disturbance's process noise raised from 3.32e-8 to 0.04 V^2 (issue 25, chosen on the real
/// .hex): the estimate's time constant 2.4 s instead of 45 min, so that a 47-kOhm load is back in
/// the 2 % band within 5 s at every +-20 % corner. It rests through the reference's edges
/// (core::kIntegralRestSamples); the price is the fastest corner's falling edge under 2 LSB of
/// noise: 1.19x its bound on the worst of 10 noise sequences, 1.05x their median
/// (`lazo hil --table --adc-noise 2 --noise-seeds 10`; 1.10x with the 45-min estimate).
StateFeedbackWeights defaultLadderWeights();

/// One plant's run of the experiment with a given design.
struct PlantEvaluation {
  plant::RcLadder ladder;
  int corner = -1;       ///< -1: the nominal plant, else the corner index (toleranceCorners)
  double inputGain = 1;  ///< the plant sees inputGain x u (1: the exact ladder)
  double noiseLsb = 0;   ///< rms ADC noise of this run
  uint64_t seed = 0;     ///< of its noise
  std::vector<EdgeMetrics> edges;
  ExperimentSummary summary;
};

/// One plant's answer to one disturbance at a constant reference (RobustTuningOptions).
struct RejectionEvaluation {
  int corner = -1;         ///< as PlantEvaluation
  double loadOhm = 0;      ///< the load switched across C2 (0: none)
  double inputOffset = 0;  ///< V, the offset added to the input
  Rejection rejection;
};

/// The design applied to the nominal plant and every corner: exactly at the experiment's noise,
/// exactly without noise (when the experiment has noise), with the input gain off by
/// +-inputGainError (alternating; when > 0); then the nominal plant at the stress noise. Then
/// each disturbance on the nominal plant and every corner.
struct RobustEvaluation {
  /// In that order; each group has the nominal plant first, then the 16 corners.
  std::vector<PlantEvaluation> plants;
  /// Each disturbance in turn (loads, then offsets), the nominal plant first, then the corners.
  std::vector<RejectionEvaluation> rejections;
  /// s, the slowest return into the 2 % band / within one ADC count over the rejections (the
  /// run's length after the disturbance when one never returns).
  double worstBackInBand = 0;
  double worstWithinOneCount = 0;
  double worstRatio = 0;       ///< settling / bound at the sample instants, every plant and edge
  double worstRatioDense = 0;  ///< the same on the dense (10-ms) grid
  size_t worstPlant = 0;       ///< index in plants of worstRatio
  double worstOvershootPercent = 0;  ///< corners and nominal
  double nominalOvershootPercent = 0;
  double worstSteadyErrorCounts = 0;
  bool allSettled = true;
  /// s, of the slowest observer pole (-ts / ln |z|): how fast the disturbance estimate, the
  /// law's integral action, follows a change.
  double observerTimeConstant = 0;
  NoiseGains noise;      ///< of the design's linear loop
  double objective = 0;  ///< what the tuning minimises (the ratios plus penalties)
};

struct RobustTuningOptions {
  double tolerance = 0.20;  ///< fraction, +- on every part
  /// The experiment each plant runs (UNO converters, delay and noise; the noise seed is offset
  /// per plant so that plants do not share a noise sequence).
  ExperimentOptions experiment = ExperimentOptions::uno(1);
  StateFeedbackOptions design;
  TimeOptimalOptions bound;  ///< options of the time-optimal bounds (limits follow `design`)
  double overshootLimitPercent = 2;    ///< constraint on every plant, % of the step
  double nominalOvershootPercent = 1;  ///< constraint on the nominal plant
  double steadyErrorLimitCounts = 2;   ///< constraint on every plant, ADC counts
  /// The objective blends the worst ratio at the sample instants (what the firmware's telemetry
  /// shows, but flat between 0.1-s steps) with the dense one (which gives the search a slope).
  double denseWeight = 0.5;
  double margin = 0.85;  ///< the penalties start at margin x each limit, to keep clear of them
  /// Fraction: every plant runs a second time seeing (1 + e) u or (1 - e) u (alternately), an
  /// actuator error. 0: not run (the disturbance runs below test the integral action itself).
  double inputGainError = 0;
  /// Disturbance runs (issue 25): every plant, noise-free with the experiment's converters, at
  /// the constant reference rejectionReference from rest, each load (Ohm, across C2) and each
  /// input offset (V) switched in at rejectionStart and recorded rejectionAfter s; the output
  /// must be back within 2 % of r within rejectionBandTime and within one ADC count within
  /// rejectionCountTime (penalised from margin x each on). Every ladder has DC gain 1, so
  /// without them a law without working integral action passes every edge.
  std::vector<double> rejectionLoads = {100e3, 47e3};
  std::vector<double> rejectionOffsets = {0.2, -0.2};
  double rejectionReference = 2.5;  ///< V
  double rejectionStart = 15;       ///< s
  double rejectionAfter = 35;       ///< s
  double rejectionBandTime = 5;     ///< s
  double rejectionCountTime = 30;   ///< s
  /// s; slower observers are penalised; 0: no limit. The tuned designs keep the disturbance
  /// estimate slow (the model mismatch of the corners kicks a fast one at every edge) and reject
  /// input disturbances mostly by their high proportional gain; this trades that for a faster
  /// integral action.
  double maxObserverTimeConstant = 0;
  /// The input's rms noise at the stress noise (linear loop, noiseGains) must stay below this
  /// fraction of the lower level's equilibrium input, or the clamp at 0 V rectifies the noise
  /// and shifts the low edge's output; penalised above.
  double maxInputNoiseFraction = 0.5;
  /// The nominal plant also runs at this noise (rms LSB) with stressSeeds noise sequences: the
  /// "still within 1.10x at 2 LSB" check. 0: not run.
  double stressNoiseLsb = 2;
  int stressSeeds = 6;
  int maxEvaluations = 800;  ///< of the objective, sampling and refinement together
  /// Progress from the calling thread: stage name, evaluations done, planned, best objective.
  std::function<void(const std::string&, int, int, double)> progress;
};

/// The nominal plant and the corners with their bounds (computed once, by GLPK).
class RobustEvaluator {
 public:
  RobustEvaluator(const plant::RcLadder& nominal, const RobustTuningOptions& options);
  RobustEvaluation evaluate(const StateFeedbackDesign& design) const;
  size_t plants() const { return cases_.size(); }

 private:
  /// The disturbance runs at a constant reference: ev's rejections and their worst times.
  void evaluateRejections(const StateFeedbackDesign& design, RobustEvaluation& ev) const;

  struct Case {
    plant::RcLadder ladder;
    int corner;
    double inputGain;
    double noiseLsb;
    uint64_t seed;
    lti::StateSpace model;  // with the input gain
    size_t bounds;          // index in bounds_
  };
  struct DisturbanceCase {
    int corner;
    double loadOhm, inputOffset;
    plant::PlantSchedule schedule;
  };
  RobustTuningOptions options_;
  std::vector<Case> cases_;
  std::vector<DisturbanceCase> disturbances_;
  mutable std::vector<BoundTable> bounds_;
};

struct RobustTuningResult {
  StateFeedbackWeights weights;  ///< the weights found
  StateFeedbackDesign design;
  RobustEvaluation evaluation;
  int evaluations = 0;
};

/// Searches log10 of (q1, q2) with r = 1 and of the process noise (w1, w2, wd), with v from the
/// experiment's noise (ladderWeights): half the budget on a Halton sample of a box of decades,
/// the rest on compass searches (steps of 0.5 decade halved down to 0.06) from the three best
/// samples. Deterministic. Throws what designStateFeedback and the bounds throw.
RobustTuningResult tuneRobust(const plant::RcLadder& nominal,
                              const RobustTuningOptions& options = RobustTuningOptions());

}  // namespace control
}  // namespace lazo
