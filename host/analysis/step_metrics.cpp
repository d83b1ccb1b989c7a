#include "host/analysis/step_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lazo {
namespace analysis {

StepMetrics stepMetrics(const std::vector<double>& t, const std::vector<double>& y, double tStep,
                        double initial, double target, const StepMetricsOptions& options) {
  if (t.size() != y.size()) throw std::invalid_argument("step metrics: t and y differ in length");
  if (target == initial) throw std::invalid_argument("step metrics: the step has no height");
  size_t first = 0;
  while (first < t.size() && t[first] < tStep) ++first;
  if (first == t.size()) throw std::invalid_argument("step metrics: no sample after the step");
  for (size_t i = first + 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) throw std::invalid_argument("step metrics: time must increase");
  }

  StepMetrics m;
  m.initial = initial;
  m.target = target;
  m.finalValue = options.finalValue ? *options.finalValue : y.back();
  m.steadyStateError = target - m.finalValue;
  const double direction = target > initial ? 1.0 : -1.0;

  double center = target, halfWidth = options.band * std::fabs(target);
  if (options.basis == SettlingBand::kFinalValue) {
    center = m.finalValue;
    halfWidth = options.band * std::fabs(m.finalValue);
  } else if (options.basis == SettlingBand::kSpan) {
    center = m.finalValue;
    halfWidth = options.band * std::fabs(m.finalValue - initial);
  }

  m.peak = y[first];
  m.peakTime = t[first] - tStep;
  double lowest = y[first];
  std::optional<size_t> lastOutside;
  std::optional<double> tLow, tHigh;
  const double span = target - initial;
  for (size_t i = first; i < t.size(); ++i) {
    if (direction * (y[i] - m.peak) > 0) {
      m.peak = y[i];
      m.peakTime = t[i] - tStep;
    }
    if (direction * (y[i] - lowest) < 0) lowest = y[i];
    if (std::fabs(y[i] - center) > halfWidth) lastOutside = i;
    const double progress = (y[i] - initial) / span;
    if (!tLow && progress >= options.riseLow) tLow = t[i];
    if (!tHigh && progress >= options.riseHigh) tHigh = t[i];
  }
  if (!lastOutside) {
    m.settlingTime = t[first] - tStep;
  } else if (*lastOutside + 1 < t.size()) {
    const size_t i = *lastOutside;
    m.settlingTime = t[i + 1] - tStep;
    if (options.interpolate) {
      // The edge of the band that y[i] is beyond is crossed between i and i + 1.
      const double edge = y[i] > center ? center + halfWidth : center - halfWidth;
      const double frac = (y[i] - edge) / (y[i] - y[i + 1]);
      if (std::isfinite(frac)) m.settlingTime = t[i] + frac * (t[i + 1] - t[i]) - tStep;
    }
  }
  if (options.interpolate && tLow && tHigh) {
    // Back from the first sample at or beyond each level to the linear crossing.
    const auto crossing = [&](double level, double atSample) {
      size_t i = first;
      while (i < t.size() && t[i] < atSample) ++i;
      if (i == first) return atSample;
      const double p0 = (y[i - 1] - initial) / span, p1 = (y[i] - initial) / span;
      return p1 > p0 ? t[i - 1] + (level - p0) / (p1 - p0) * (t[i] - t[i - 1]) : atSample;
    };
    tLow = crossing(options.riseLow, *tLow);
    tHigh = crossing(options.riseHigh, *tHigh);
  }
  if (tLow && tHigh) m.riseTime = *tHigh - *tLow;
  m.step = target - options.stepFrom.value_or(initial);
  m.overshoot = std::max(0.0, direction * (m.peak - target));
  m.overshootPercent = m.step != 0 ? 100.0 * m.overshoot / std::fabs(m.step) : 0;
  const double finalSpan = std::fabs(m.finalValue - initial);
  m.overshootPercentStepinfo =
      finalSpan > 0 ? 100.0 * std::max(0.0, direction * (m.peak - m.finalValue)) / finalSpan : 0;
  m.undershoot = std::max(0.0, -direction * (lowest - initial));
  return m;
}

ControlEffort controlEffort(const std::vector<double>& t, const std::vector<double>& u,
                            double tStep) {
  if (t.size() != u.size()) throw std::invalid_argument("control effort: t and u differ in length");
  size_t first = 0;
  while (first < t.size() && t[first] < tStep) ++first;
  if (first == t.size()) throw std::invalid_argument("control effort: no sample after the step");
  ControlEffort c;
  c.max = c.min = u[first];
  c.peakTime = t[first] - tStep;
  for (size_t i = first; i < t.size(); ++i) {
    if (std::fabs(u[i]) > c.peak) {
      c.peak = std::fabs(u[i]);
      c.peakTime = t[i] - tStep;
    }
    c.max = std::max(c.max, u[i]);
    c.min = std::min(c.min, u[i]);
  }
  c.finalValue = u.back();
  return c;
}

}  // namespace analysis
}  // namespace lazo
