#include "host/identify/rlc_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lazo {
namespace identify {

namespace {

std::vector<double> smoothed(const std::vector<double>& v, std::size_t from, std::size_t to,
                             std::size_t width) {
  std::vector<double> out(to - from);
  const std::size_t half = width / 2;
  for (std::size_t k = from; k < to; ++k) {
    const std::size_t a = k >= from + half ? k - half : from;
    const std::size_t b = std::min(to, k + half + 1);
    double sum = 0;
    for (std::size_t j = a; j < b; ++j) sum += v[j];
    out[k - from] = sum / double(b - a);
  }
  return out;
}

}  // namespace

CapacitanceEstimate capacitanceFromStep(const std::vector<double>& t,
                                        const std::vector<double>& vcIn,
                                        const std::vector<double>& iIn, std::size_t from,
                                        std::size_t to, std::size_t smoothing) {
  if (to > t.size() || to > vcIn.size() || to > iIn.size() || to < from + 3) {
    throw std::invalid_argument("capacitance: the window is empty or outside the log");
  }
  const std::vector<double> vc = smoothed(vcIn, from, to, std::max<std::size_t>(1, smoothing));
  const std::vector<double> i = smoothed(iIn, from, to, std::max<std::size_t>(1, smoothing));
  std::vector<double> dv, im;
  double dvMax = 0, iMax = 0;
  for (std::size_t k = 1; k < vc.size(); ++k) {
    const double d = (vc[k] - vc[k - 1]) / (t[from + k] - t[from + k - 1]);
    dv.push_back(d);
    // The backward difference is the slope at the interval's midpoint; pairing it with the
    // current there (the mean of the two samples) removes a bias of half a sample.
    im.push_back(0.5 * (i[k] + i[k - 1]));
    dvMax = std::max(dvMax, std::abs(d));
    iMax = std::max(iMax, std::abs(im.back()));
  }
  if (!(dvMax > 0)) throw std::invalid_argument("capacitance: vC does not change after the step");
  std::vector<double> c;
  for (std::size_t k = 0; k < dv.size(); ++k) {
    if (std::abs(im[k]) > 0.2 * iMax && dv[k] != 0) c.push_back(im[k] / dv[k]);
  }
  if (c.size() < 3) throw std::invalid_argument("capacitance: too few samples where vC moves");
  std::sort(c.begin(), c.end());
  CapacitanceEstimate e;
  e.samples = c.size();
  e.c = c[c.size() / 2];
  e.spread = (c[3 * c.size() / 4] - c[c.size() / 4]) / std::abs(e.c);
  if (!(e.c > 0)) {
    throw std::invalid_argument(
        "capacitance: i / (dvC/dt) is not positive (are the current's "
        "sign and column right?)");
  }
  return e;
}

RlcParameters rlcFromDenominator(double tau1, double tau2, double c) {
  if (!(c > 0)) throw std::invalid_argument("RLC: C must be positive");
  return {(tau1 + tau2) / c, tau1 * tau2 / c, c};
}

CurrentCheck checkCurrent(const std::vector<double>& t, const std::vector<double>& vcIn,
                          const std::vector<double>& iIn, double c, std::size_t from,
                          std::size_t to, std::size_t smoothing) {
  if (to > t.size() || to > vcIn.size() || to > iIn.size() || to < from + 3) {
    throw std::invalid_argument("current check: the window is empty or outside the log");
  }
  // Smoothed as for the capacitance: the check judges the same derivative C was taken from.
  const std::vector<double> vc = smoothed(vcIn, from, to, std::max<std::size_t>(1, smoothing));
  const std::vector<double> i = smoothed(iIn, from, to, std::max<std::size_t>(1, smoothing));
  CurrentCheck r;
  double sum = 0;
  for (std::size_t k = 1; k < vc.size(); ++k) {
    r.tMid.push_back(0.5 * (t[from + k] + t[from + k - 1]));
    r.estimated.push_back(c * (vc[k] - vc[k - 1]) / (t[from + k] - t[from + k - 1]));
    r.measured.push_back(0.5 * (i[k] + i[k - 1]));
    const double d = r.estimated.back() - r.measured.back();
    sum += d * d;
    r.peakMeasured = std::max(r.peakMeasured, std::abs(r.measured.back()));
    r.peakEstimated = std::max(r.peakEstimated, std::abs(r.estimated.back()));
  }
  r.rms = std::sqrt(sum / static_cast<double>(r.tMid.size()));
  r.rmsRelative = r.peakMeasured > 0 ? r.rms / r.peakMeasured : 0;
  return r;
}

}  // namespace identify
}  // namespace lazo
