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

/// The weights tuneRobust finds with its default options for the seed's nominal ladder
/// (`lazo design --controller state-feedback --robust`), rounded to three digits: Q = diag(124,
/// 8610), R = 1, W = diag(0.0275, 0.0583, 3.32e-8) V^2, v for 1 LSB rms of noise.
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

/// The design applied to the nominal plant and every corner: exactly at the experiment's noise,
/// exactly without noise (when the experiment has noise), with the input gain off by
/// +-inputGainError (alternating; when > 0); then the nominal plant at the stress noise.
struct RobustEvaluation {
  /// In that order; each group has the nominal plant first, then the 16 corners.
  std::vector<PlantEvaluation> plants;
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
  /// actuator or load error. Every ladder has DC gain 1, so without these runs the steady-error
  /// constraint would not see a loop that cannot reject a disturbance. 0: not run.
  double inputGainError = 0.01;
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
  struct Case {
    plant::RcLadder ladder;
    int corner;
    double inputGain;
    double noiseLsb;
    uint64_t seed;
    lti::StateSpace model;  // with the input gain
    size_t bounds;          // index in bounds_
  };
  RobustTuningOptions options_;
  std::vector<Case> cases_;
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
