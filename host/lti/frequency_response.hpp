#pragma once
/// Frequency response of a loop: Bode data, gain and phase margins with their crossover
/// frequencies (continuous L(jw), discrete L(e^{jw ts}) up to Nyquist pi/ts).
#include <functional>
#include <optional>
#include <vector>

#include "host/lti/transfer_function.hpp"

namespace lazo {
namespace lti {

struct BodeData {
  std::vector<double> w;            ///< rad/s, increasing
  std::vector<double> magnitudeDb;  ///< 20 log10 |G|
  std::vector<double> phaseDeg;     ///< unwrapped along w, starting in (-360, 0] for w -> 0
};

/// A log-spaced grid that covers the poles and zeros of g by two decades each side (a default
/// of 0.01..100 rad/s if it has none away from the origin); discrete grids end at Nyquist.
std::vector<double> frequencyGrid(const TransferFunction& g, int points = 2000);
BodeData bode(const TransferFunction& g, const std::vector<double>& w);
BodeData bode(const TransferFunction& g);

struct Margins {
  /// |1/L| at the phase crossover closest to instability (smallest |GM dB|); empty: infinite
  /// (the phase never crosses -180 deg), which is not a number in JSON.
  std::optional<double> gainMargin;
  std::optional<double> gainMarginDb;
  std::optional<double> phaseCrossover;  ///< rad/s, where the reported GM is read
  /// 180 + arg L at the gain crossover with the smallest margin, deg in (-180, 180]; empty when
  /// |L| never crosses 1.
  std::optional<double> phaseMargin;
  std::optional<double> gainCrossover;  ///< rad/s
  std::vector<double> phaseCrossovers;  ///< all, rad/s
  std::vector<double> gainCrossovers;   ///< all, rad/s
  bool closedLoopStable = false;        ///< poles of 1 + L in the open left half plane / unit disc
  /// Delay margin PM / wc (s); for discrete loops also in s.
  std::optional<double> delayMargin;
};

/// Margins of the open loop L under negative unity feedback (MATLAB's margin). Crossovers are
/// bracketed on a dense grid (frequencyGrid with 5000 points) and refined by bisection to
/// 1e-12 relative; a discrete loop real and negative at Nyquist has a phase crossover there.
Margins margins(const TransferFunction& loop);

/// The root of f's sign change within [lo, hi] (f(lo) and f(hi) of opposite signs), by bisection
/// to 1e-13 relative.
double bisectSignChange(const std::function<double(double)>& f, double lo, double hi);

/// True if every closed-loop pole of g / (1 + g) lies strictly inside the stability region.
bool closedLoopStable(const TransferFunction& loop);
/// True if every pole of g lies strictly inside the stability region.
bool isStable(const TransferFunction& g);

}  // namespace lti
}  // namespace lazo
