#include "host/identify/chen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "host/text/number_format.hpp"

namespace lazo {
namespace identify {

namespace {

using text::formatNumber;

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double sum = 0;
  for (std::size_t k = from; k < to; ++k) sum += v[k];
  return sum / static_cast<double>(to - from);
}

}  // namespace

ChenEstimate chenFromPoints(double t1, double k1, double k2, double k3) {
  ChenEstimate e;
  e.t1 = t1;
  e.k1 = k1;
  e.k2 = k2;
  e.k3 = k3;
  e.b =
      4 * k1 * k1 * k1 * k3 - 3 * k1 * k1 * k2 * k2 - 4 * k2 * k2 * k2 + k3 * k3 + 6 * k1 * k2 * k3;
  const double den = k1 * k1 + k2;
  if (!(t1 > 0) || !std::isfinite(t1)) {
    e.reason = "t1 must be positive, got " + formatNumber(t1);
    return e;
  }
  if (!std::isfinite(e.b) || std::abs(den) < 1e-300) {
    e.reason = "k1^2 + k2 = 0";
    return e;
  }
  if (!(e.b > 0)) {
    e.reason = "b = " + formatNumber(e.b) + " <= 0 (complex or repeated poles)";
    return e;
  }
  const double sb = std::sqrt(e.b);
  double a1 = (k1 * k2 + k3 - sb) / (2 * den);
  double a2 = (k1 * k2 + k3 + sb) / (2 * den);
  if (!(a1 > 0 && a1 < 1) || !(a2 > 0 && a2 < 1)) {
    e.alpha1 = a1;
    e.alpha2 = a2;
    e.reason =
        "alpha1 = " + formatNumber(a1) + ", alpha2 = " + formatNumber(a2) + " not both in (0, 1)";
    return e;
  }
  // Which alpha is which is only a naming question (den may be negative): present T1 >= T2 and
  // compute beta for that order so that T3 = beta (T1 - T2) + T1 holds as printed.
  if (a1 < a2) std::swap(a1, a2);
  e.alpha1 = a1;
  e.alpha2 = a2;
  e.beta = (k1 + a2) / (a1 - a2);
  e.tau1 = -t1 / std::log(a1);
  e.tau2 = -t1 / std::log(a2);
  e.tau3 = e.beta * (e.tau1 - e.tau2) + e.tau1;
  if (!std::isfinite(e.tau1) || !std::isfinite(e.tau2) || !std::isfinite(e.tau3) ||
      !(e.tau1 > e.tau2)) {
    e.reason = "time constants not finite and distinct";
    return e;
  }
  e.valid = true;
  return e;
}

double chenModelStep(double k, double tau1, double tau2, double tau3, double a, double t) {
  if (t < 0) return 0;
  const double c1 = (tau3 - tau1) / (tau1 - tau2);
  const double c2 = (tau3 - tau2) / (tau2 - tau1);
  return k * a * (1 + c1 * std::exp(-t / tau1) + c2 * std::exp(-t / tau2));
}

namespace detail {
double copiedWrongBeta(double k1, double k2, double k3) {
  const double b =
      4 * k1 * k1 * k1 * k3 - 3 * k1 * k1 * k2 * k2 - 4 * k2 * k2 * k2 + k3 * k3 + 6 * k1 * k2 * k3;
  const double sb = std::sqrt(b);
  return (2 * k1 * k1 * k1 + 3 * k1 * k2 + k3 - sb) / sb;
}
}  // namespace detail

std::vector<StepSegment> findSteps(const std::vector<double>& t, const std::vector<double>& u,
                                   const std::vector<double>& y) {
  const std::size_t n = t.size();
  if (u.size() != n || y.size() != n) {
    throw std::invalid_argument("step log: time, input and output have different lengths");
  }
  if (n < kMinSamples) {
    throw std::invalid_argument("step log: too few samples (" + std::to_string(n) + "; at least " +
                                std::to_string(kMinSamples) + " are needed)");
  }
  for (std::size_t k = 1; k < n; ++k) {
    if (!(t[k] > t[k - 1])) {
      throw std::invalid_argument("step log: time does not increase at data row " +
                                  std::to_string(k + 1) + " (t = " + formatNumber(t[k]) +
                                  " after t = " + formatNumber(t[k - 1]) + ")");
    }
  }
  const auto [lo, hi] = std::minmax_element(u.begin(), u.end());
  const double range = *hi - *lo;
  if (!(range > 1e-9 * std::max(1.0, std::max(std::abs(*lo), std::abs(*hi))))) {
    throw std::invalid_argument("step log: no step in the input (it is constant at " +
                                formatNumber(u.front()) + ")");
  }
  // A step is a jump between consecutive samples; of a run of jumps (an input that needs two
  // samples to change) the last one starts the segment, when the input has fully changed.
  const double threshold = 0.1 * range;
  std::vector<std::size_t> onsets;
  for (std::size_t k = 1; k < n; ++k) {
    if (std::abs(u[k] - u[k - 1]) > threshold) {
      if (!onsets.empty() && onsets.back() == k - 1)
        onsets.back() = k;
      else
        onsets.push_back(k);
    }
  }
  if (onsets.empty()) {
    throw std::invalid_argument(
        "step log: no step in the input (it changes by at most 10 % of its range between "
        "samples: a ramp or noise, not a step)");
  }
  std::vector<StepSegment> steps;
  for (std::size_t i = 0; i < onsets.size(); ++i) {
    StepSegment s;
    s.onset = onsets[i];
    s.end = i + 1 < onsets.size() ? onsets[i + 1] : n;
    const std::size_t before = i == 0 ? 0 : onsets[i - 1];
    s.t0 = t[s.onset];
    s.u0 = mean(u, before, s.onset);
    s.amplitude = mean(u, s.onset, s.end) - s.u0;
    s.y0 = mean(y, std::max(before, s.onset >= 10 ? s.onset - 10 : 0), s.onset);
    const std::size_t len = s.end - s.onset;
    s.yFinal = mean(y, s.end - std::max<std::size_t>(1, len / 20), s.end);
    steps.push_back(s);
  }
  return steps;
}

StepSegment truncateSegment(const StepSegment& step, std::size_t end,
                            const std::vector<double>& y) {
  if (end <= step.onset || end > y.size()) {
    throw std::invalid_argument("step segment: the cut lies outside the segment");
  }
  StepSegment s = step;
  s.end = std::min(step.end, end);
  const std::size_t len = s.end - s.onset;
  s.yFinal = mean(y, s.end - std::max<std::size_t>(1, len / 20), s.end);
  return s;
}

namespace {

/// A step's samples as Chen's method reads them: time from the step, the smoothed output, and
/// the estimate and RMS error at a t1.
struct ChenSegment {
  const std::vector<double>& y;
  const StepSegment& step;
  double gain = 0, span = 0;  ///< K, K A
  std::vector<double> tau;    ///< s from the step
  std::vector<double> ys;     ///< the output, smoothed
  std::size_t len() const { return tau.size(); }

  /// ys at x s from the step, interpolated linearly.
  double yAt(double x) const {
    auto it = std::upper_bound(tau.begin(), tau.end(), x);
    if (it == tau.begin()) return ys.front();
    if (it == tau.end()) return ys.back();
    const std::size_t k = static_cast<std::size_t>(it - tau.begin());
    const double w = (x - tau[k - 1]) / (tau[k] - tau[k - 1]);
    return ys[k - 1] + w * (ys[k] - ys[k - 1]);
  }
  ChenEstimate estimateAt(double t1, double& y1, double& y2, double& y3) const {
    y1 = yAt(t1);
    y2 = yAt(2 * t1);
    y3 = yAt(3 * t1);
    return chenFromPoints(t1, (y1 - step.y0) / span - 1, (y2 - step.y0) / span - 1,
                          (y3 - step.y0) / span - 1);
  }
  /// The model's RMS error against every stride-th sample of the (unsmoothed) output.
  double rmsOf(const ChenEstimate& e, std::size_t stride) const {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < len(); k += stride) {
      const double m =
          step.y0 + chenModelStep(gain, e.tau1, e.tau2, e.tau3, step.amplitude, tau[k]);
      const double d = y[step.onset + k] - m;
      sum += d * d;
      ++count;
    }
    return std::sqrt(sum / static_cast<double>(count));
  }
};

ChenSegment chenSegment(const std::vector<double>& t, const std::vector<double>& y,
                        const StepSegment& step, std::size_t smoothing) {
  if (step.end > t.size() || step.end > y.size() || step.onset >= step.end) {
    throw std::invalid_argument("Chen: the step segment lies outside the log");
  }
  const std::size_t len = step.end - step.onset;
  if (len < kMinSamples) {
    throw std::invalid_argument(
        "Chen: too few samples after the step at t = " + formatNumber(step.t0) + " (" +
        std::to_string(len) + "; at least " + std::to_string(kMinSamples) + " are needed)");
  }
  ChenSegment seg{y, step, step.gain(), 0, std::vector<double>(len), std::vector<double>(len)};
  seg.span = seg.gain * step.amplitude;
  if (!(std::abs(seg.span) > 0) || !std::isfinite(seg.span)) {
    throw std::invalid_argument("Chen: the output does not respond to the step at t = " +
                                formatNumber(step.t0) + " (final value equals the initial one)");
  }
  const std::size_t half = smoothing / 2;
  for (std::size_t k = 0; k < len; ++k) {
    seg.tau[k] = t[step.onset + k] - step.t0;
    const std::size_t a = k >= half ? k - half : 0;
    const std::size_t b = std::min(len, k + half + 1);
    seg.ys[k] = mean(y, step.onset + a, step.onset + b);
  }
  return seg;
}

/// The estimate at the given t1, into fit.
void fitAtGivenT1(const ChenSegment& seg, double t1, ChenFit& fit) {
  if (3 * t1 > seg.tau.back()) {
    throw std::invalid_argument("Chen: 3 t1 = " + formatNumber(3 * t1) +
                                " s lies beyond the step's segment (" +
                                formatNumber(seg.tau.back()) + " s)");
  }
  fit.estimate = seg.estimateAt(t1, fit.y1, fit.y2, fit.y3);
  if (!fit.estimate.valid) {
    throw std::invalid_argument("Chen: t1 = " + formatNumber(t1) +
                                " s gives no valid estimate: " + fit.estimate.reason);
  }
  fit.candidatesValid = 1;
}

/// The valid estimate of the smallest RMS error among log-spaced t1 from 2 samples to a third
/// of the segment, into fit; returns the rejected t1's reasons, for the messages.
std::string searchT1(const ChenSegment& seg, const ChenOptions& options, ChenFit& fit) {
  const std::size_t len = seg.len();
  std::vector<double> dts(len - 1);
  for (std::size_t k = 1; k < len; ++k) dts[k - 1] = seg.tau[k] - seg.tau[k - 1];
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  const double tMin = 2 * dts[dts.size() / 2];
  const double tMax = seg.tau.back() / 3;
  if (!(tMax > tMin)) {
    throw std::invalid_argument("Chen: the step's segment is too short for three points");
  }
  // The search scores candidates on at most ~4000 samples to stay fast on long logs; the
  // winner's RMS is then computed on all of them.
  const std::size_t stride = std::max<std::size_t>(1, len / 4000);
  const std::size_t count = std::max<std::size_t>(2, options.candidates);
  double best = std::numeric_limits<double>::infinity();
  std::map<std::string, std::size_t> failures;
  for (std::size_t i = 0; i < count; ++i) {
    const double t1 = tMin * std::pow(tMax / tMin, double(i) / double(count - 1));
    double y1, y2, y3;
    const ChenEstimate e = seg.estimateAt(t1, y1, y2, y3);
    if (!e.valid) {
      const std::string key = e.reason.rfind("b =", 0) == 0 ? "b <= 0 (complex or repeated poles)"
                              : e.reason.rfind("alpha", 0) == 0 ? "an alpha outside (0, 1)"
                                                                : e.reason;
      ++failures[key];
      continue;
    }
    ++fit.candidatesValid;
    const double rms = seg.rmsOf(e, stride);
    if (rms < best) {
      best = rms;
      fit.estimate = e;
      fit.y1 = y1;
      fit.y2 = y2;
      fit.y3 = y3;
    }
  }
  std::string failureSummary;
  for (const auto& [reason, n] : failures) {
    failureSummary += (failureSummary.empty() ? "" : "; ") + reason + " at " + std::to_string(n);
  }
  if (fit.candidatesValid == 0) {
    throw std::invalid_argument(
        "Chen: no t1 among " + std::to_string(count) + " tried (" + formatNumber(tMin) + " to " +
        formatNumber(tMax) + " s) gives a valid estimate: " + failureSummary +
        ". Chen's method needs an overdamped response (two real distinct poles); an "
        "oscillating step response has complex poles");
  }
  fit.automatic = true;
  return failureSummary;
}

}  // namespace

ChenFit fitChen(const std::vector<double>& t, const std::vector<double>& y, const StepSegment& step,
                const ChenOptions& options) {
  const ChenSegment seg = chenSegment(t, y, step, options.smoothing);
  ChenFit fit;
  fit.step = step;
  fit.k = seg.gain;
  std::string failureSummary;  // of the automatic search's rejected t1, for the messages
  if (options.t1) {
    fitAtGivenT1(seg, *options.t1, fit);
  } else {
    failureSummary = searchT1(seg, options, fit);
  }
  fit.rms = seg.rmsOf(fit.estimate, 1);
  // Relative to the largest excursion, not to |K A|: a response with a slow zero (ia/Va) peaks
  // far above its final value, and its fit should be judged on that scale.
  double excursion = std::abs(seg.span);
  for (double v : seg.ys) excursion = std::max(excursion, std::abs(v - step.y0));
  fit.rmsRelative = fit.rms / excursion;
  if (fit.rmsRelative > options.maxRmsRelative) {
    throw std::invalid_argument(
        "Chen: the best estimate (t1 = " + formatNumber(fit.estimate.t1) + " s, " +
        std::to_string(fit.candidatesValid) + " valid t1" +
        (failureSummary.empty() ? "" : "; rejected: " + failureSummary) +
        ") leaves an RMS error of " + formatNumber(100 * fit.rmsRelative) +
        " % of the response (limit " + formatNumber(100 * options.maxRmsRelative) +
        " %): the step is not that of two real poles (b > 0 and the alpha checks hold only at "
        "isolated t1, as for an oscillating, underdamped response)");
  }
  fit.model.resize(seg.len());
  for (std::size_t k = 0; k < seg.len(); ++k) {
    fit.model[k] = step.y0 + chenModelStep(fit.k, fit.estimate.tau1, fit.estimate.tau2,
                                           fit.estimate.tau3, step.amplitude, seg.tau[k]);
  }
  return fit;
}

}  // namespace identify
}  // namespace lazo
