#pragma once
/// Step-response metrics of sampled signals (seed's figures, MATLAB/Octave stepinfo,
/// python-control).
#include <optional>
#include <vector>

namespace lazo {
namespace analysis {

/// What the 2 % band is measured around and relative to.
enum class SettlingBand {
  kTarget,      ///< |y - target| <= band |target|: the seed's square-wave edges (001, Fig. 11)
  kFinalValue,  ///< |y - yf| <= band |yf|: the seed's Simulink steps ("2 % of the final value")
  kSpan,        ///< |y - yf| <= band |yf - yi|: MATLAB/Octave stepinfo
};

struct StepMetricsOptions {
  double band = 0.02;
  SettlingBand basis = SettlingBand::kTarget;
  double riseLow = 0.1;  ///< rise time from riseLow to riseHigh of the span
  double riseHigh = 0.9;
  /// false: settling and rise times are sample instants (python-control, see settlingTime);
  /// true: the band and rise-level crossings are interpolated linearly between samples (MATLAB
  /// stepinfo), exact to O(dt^2) on smooth responses.
  bool interpolate = false;
  /// Where the step starts, for StepMetrics::overshootPercent's |step| = |target - stepFrom|:
  /// e.g. the reference before a square-wave edge, so that every run of one reference (and the
  /// seed's figures) is measured on the same step. Empty: the initial value yi.
  std::optional<double> stepFrom;
  /// The final value when it is known (a stable loop's DC gain times the step, as MATLAB's
  /// stepinfo(sys)): yf for the bands and the stepinfo overshoot, so that a window that ends
  /// before the response has settled does not take its last sample for yf. Empty: the last
  /// sample.
  std::optional<double> finalValue;
};

struct StepMetrics {
  double initial = 0;     ///< yi, the value before the step
  double target = 0;      ///< the reference after the step
  double finalValue = 0;  ///< yf, options.finalValue or the last sample of the window
  /// Time from the step to the first sample after which every sample stays in the band (no
  /// interpolation, as python-control); empty when the last sample is outside the band.
  std::optional<double> settlingTime;
  std::optional<double> riseTime;  ///< empty when the span is never crossed
  double peak = 0;                 ///< extreme value in the step's direction
  double peakTime = 0;             ///< from the step
  double step = 0;                 ///< target - (options.stepFrom or yi), signed, in y's units
  double overshoot = 0;  ///< beyond the target in the step's direction, >= 0, in y's units
  /// lazo's overshoot everywhere: percent of the step beyond the target, in the step's direction,
  /// 100 overshoot / |step| (>= 0). On a falling edge this is the dip below the new, lower target
  /// (reported as "undershoot" in text). It equals MATLAB's stepinfo(y, t, target, stepFrom).
  double overshootPercent = 0;
  /// MATLAB stepinfo with the measured final value: 100 (peak - yf) / |yf - yi|, >= 0 (used by
  /// `lazo design` and `lazo model`, whose specs are stated that way).
  double overshootPercentStepinfo = 0;
  double undershoot = 0;        ///< excursion against the step's direction beyond yi, >= 0
  double steadyStateError = 0;  ///< target - yf
};

/// Peak control effort of a command u(t) over the window from tStep on (seed Fig. 7, 9).
struct ControlEffort {
  double peak = 0;      ///< max |u|, in u's units
  double peakTime = 0;  ///< from the step, s
  double max = 0;       ///< largest u
  double min = 0;       ///< smallest u
  double finalValue = 0;
};
/// Throws std::invalid_argument for mismatched lengths or no sample at or after tStep.
ControlEffort controlEffort(const std::vector<double>& t, const std::vector<double>& u,
                            double tStep = 0);

/// Metrics of y(t) over the window from tStep to the end of t; samples before tStep are ignored.
/// Throws std::invalid_argument for mismatched or empty vectors, a non-increasing time, or a step
/// with target == initial.
StepMetrics stepMetrics(const std::vector<double>& t, const std::vector<double>& y, double tStep,
                        double initial, double target,
                        const StepMetricsOptions& options = StepMetricsOptions());

}  // namespace analysis
}  // namespace lazo
