#pragma once
/// Chen's three-point identification (seed 000, items 2 and 5) of
///   G(s) = K (T3 s + 1) / ((T1 s + 1)(T2 s + 1))
/// from a step response: samples y(t1), y(2 t1), y(3 t1) after the step (delay removed),
/// k_i = y_i / (K A) - 1, and (notes/toolchain.md)
///   b  = 4 k1^3 k3 - 3 k1^2 k2^2 - 4 k2^3 + k3^2 + 6 k1 k2 k3       (> 0: real distinct poles)
///   a1 = (k1 k2 + k3 - sqrt(b)) / (2 (k1^2 + k2)),  a2 = (k1 k2 + k3 + sqrt(b)) / (2 (k1^2 + k2))
///   beta = (k1 + a2) / (a1 - a2)
///   T1 = -t1 / ln(a1),  T2 = -t1 / ln(a2),  T3 = beta (T1 - T2) + T1
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace lazo {
namespace identify {

/// What the three normalised points give, valid or not.
struct ChenEstimate {
  bool valid = false;
  std::string reason;  ///< why not valid: names the failed check and its value
  double t1 = 0;       ///< s
  double k1 = 0, k2 = 0, k3 = 0;
  double b = 0;  ///< discriminant; > 0 for real distinct poles
  double alpha1 = 0, alpha2 = 0, beta = 0;
  double tau1 = 0, tau2 = 0, tau3 = 0;  ///< T1 >= T2 (sorted), T3; s
};

/// Chen's formulas on normalised points k_i = y(i t1)/(K A) - 1. Never throws: an invalid
/// estimate says why (b <= 0: complex or repeated poles; an alpha outside (0, 1): the data are
/// not a sum of two decaying exponentials at this t1; k1^2 + k2 = 0).
ChenEstimate chenFromPoints(double t1, double k1, double k2, double k3);

/// Step response of K (T3 s + 1)/((T1 s + 1)(T2 s + 1)) to a step of amplitude a at t = 0,
/// evaluated at t >= 0 (s); 0 for t < 0. T1 != T2.
double chenModelStep(double k, double tau1, double tau2, double tau3, double a, double t);

namespace detail {
/// The widely copied WRONG beta, (2 k1^3 + 3 k1 k2 + k3 - sqrt(b)) / sqrt(b) (it equals
/// -2 (beta + 1)). Kept only so that a regression test can prove lazo does not compute it.
double copiedWrongBeta(double k1, double k2, double k3);
}  // namespace detail

/// One step found in a log: the input jumps from u0 to u0 + amplitude at sample `onset` and
/// holds until sample `end` (exclusive), where the next step (if any) begins.
struct StepSegment {
  std::size_t onset = 0;
  std::size_t end = 0;
  double t0 = 0;         ///< time of the first sample with the new input, s
  double u0 = 0;         ///< input level before the step
  double amplitude = 0;  ///< A = input after - input before
  double y0 = 0;         ///< output before the step (mean of up to 10 samples just before)
  double yFinal = 0;     ///< output at the end of the segment (mean of its last 5 %)
  double gain() const { return (yFinal - y0) / amplitude; }
};

/// All input steps of a sampled log (t strictly increasing). A step is a sample-to-sample change
/// of u larger than 10 % of u's range. Throws std::invalid_argument when there are fewer than
/// kMinSamples samples, t does not increase, u is constant (no step), or the first step has no
/// sample before it.
std::vector<StepSegment> findSteps(const std::vector<double>& t, const std::vector<double>& u,
                                   const std::vector<double>& y);

/// The segment cut at sample end (exclusive, > onset), its final value recomputed from y.
StepSegment truncateSegment(const StepSegment& step, std::size_t end, const std::vector<double>& y);

constexpr std::size_t kMinSamples = 20;  ///< fewer samples cannot carry a second-order step

struct ChenOptions {
  std::optional<double> t1;      ///< s from the onset; empty: chosen automatically
  std::size_t candidates = 400;  ///< t1 values tried in the automatic search (log-spaced)
  std::size_t smoothing = 1;     ///< centred moving average (samples) before reading the points
  /// A fit whose RMS error exceeds this share of the response's largest excursion is refused: an
  /// oscillating response can pass b > 0 and the alpha checks at isolated t1 values and still not
  /// be two real poles.
  double maxRmsRelative = 0.05;
};

struct ChenFit {
  StepSegment step;
  double k = 0;  ///< static gain (output units per input unit) from the final value
  ChenEstimate estimate;
  double y1 = 0, y2 = 0, y3 = 0;  ///< output at t1, 2 t1, 3 t1 (after smoothing)
  double rms = 0;                 ///< RMS error of the model against the segment's samples
  double rmsRelative = 0;         ///< rms / the response's largest |y - y0| (|K A| if monotonic)
  bool automatic = false;         ///< t1 chosen by the search
  std::size_t candidatesValid = 0;
  /// Model response at the segment's sample times (same indices as the log, onset..end).
  std::vector<double> model;
};

/// Fits the segment of (t, y). With options.t1 set, uses it and throws std::invalid_argument
/// with Chen's failed check when the estimate is invalid; otherwise tries log-spaced t1 from
/// 2 samples to a third of the segment and keeps the valid one with the smallest RMS error,
/// throwing std::invalid_argument (naming the checks that failed) when none is valid, or when
/// the chosen fit's RMS error exceeds options.maxRmsRelative.
ChenFit fitChen(const std::vector<double>& t, const std::vector<double>& y, const StepSegment& step,
                const ChenOptions& options = ChenOptions());

}  // namespace identify
}  // namespace lazo
