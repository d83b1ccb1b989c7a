#pragma once
/// Seed 000, items 2 and 3: the physical R, L, C of a series RLC from a step log of ve, vC, i.
///   C = i / (dvC/dt)  (backward differences),  then from vC/ve = 1/(LC s^2 + RC s + 1) and the
///   identified denominator (T1 s + 1)(T2 s + 1):  R = (T1 + T2)/C,  L = T1 T2 / C.
#include <cstddef>
#include <vector>

namespace lazo {
namespace identify {

struct CapacitanceEstimate {
  double c = 0;             ///< F, median of the pointwise estimates
  double spread = 0;        ///< interquartile range / median of the pointwise estimates
  std::size_t samples = 0;  ///< pointwise estimates used
};

/// C from samples [from, to) of a step: the median of pointwise i / (dvC/dt) over the samples
/// where |i| exceeds 20 % of its largest value in the window (elsewhere both are small and the
/// quotient is noise over noise). smoothing > 1 applies a centred moving average of that many
/// samples to vC and i first (for noisy logs). Throws std::invalid_argument when vC does not
/// move or fewer than 3 estimates remain.
CapacitanceEstimate capacitanceFromStep(const std::vector<double>& t, const std::vector<double>& vc,
                                        const std::vector<double>& i, std::size_t from,
                                        std::size_t to, std::size_t smoothing = 1);

struct RlcParameters {
  double r = 0;  ///< Ohm
  double l = 0;  ///< H
  double c = 0;  ///< F
};

/// R and L from the identified denominator's time constants (s) and C (F).
RlcParameters rlcFromDenominator(double tau1, double tau2, double c);

/// Item 3: i_est = C dvC/dt by backward differences over [from, to), one value per sample
/// from + 1 .. to - 1, stamped at the midpoint of each difference interval (tMid); vC and i
/// first smoothed over `smoothing` samples, as capacitanceFromStep does.
struct CurrentCheck {
  std::vector<double> tMid;       ///< s
  std::vector<double> estimated;  ///< A, C (vC[k] - vC[k-1]) / (t[k] - t[k-1])
  std::vector<double> measured;   ///< A, (i[k] + i[k-1]) / 2: the measured current at tMid
  double rms = 0;                 ///< A
  double peakMeasured = 0, peakEstimated = 0;  ///< A, largest |i|
  double rmsRelative = 0;                      ///< rms / peakMeasured
};
CurrentCheck checkCurrent(const std::vector<double>& t, const std::vector<double>& vc,
                          const std::vector<double>& i, double c, std::size_t from, std::size_t to,
                          std::size_t smoothing = 1);

/// Verdicts printed with the estimates: C from pointwise ratios whose interquartile spread is
/// above this is not trusted (a noisy derivative), nor an item-3 check whose RMS error is above
/// this fraction of the measured peak.
constexpr double kMaxCapacitanceSpread = 0.5;
constexpr double kMaxCurrentCheckRms = 0.1;

}  // namespace identify
}  // namespace lazo
