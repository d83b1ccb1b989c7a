#pragma once
/// Closed-loop specifications for a unit (or given) reference step, and their translation into
/// s-plane boundaries (seed 001, Apendice B).
#include <array>
#include <optional>
#include <string>

#include "host/analysis/step_metrics.hpp"

namespace lazo {
namespace design {

enum class Spec { kSettling, kOvershoot, kSteadyState, kPhaseMargin, kGainMargin, kPeakControl };
constexpr int kSpecCount = 6;
constexpr std::array<Spec, kSpecCount> kAllSpecs = {Spec::kSettling,    Spec::kOvershoot,
                                                    Spec::kSteadyState, Spec::kPhaseMargin,
                                                    Spec::kGainMargin,  Spec::kPeakControl};
/// Short identifier for text and JSON: "settling", "overshoot", "steady_state", "phase_margin",
/// "gain_margin", "peak_control".
const char* specKey(Spec s);

struct Specs {
  double settlingTime = 5;  ///< 2 % settling time must be <= this, s (seed: 5 s)
  double overshoot = 0.05;  ///< overshoot must be < this, fraction of the final value (seed: 5 %)
  bool zeroSteadyStateError = true;   ///< seed: zero steady-state error to a step
  double phaseMargin = 30;            ///< must be > this, deg (seed: 30 deg)
  double gainMarginDb = 6;            ///< must be > this, dB (seed: 6 dB)
  std::optional<double> peakControl;  ///< peak |u| must be <= this, V (none in the seed)
  double stepAmplitude = 1;           ///< reference step, V (seed: unit step)
  double band = 0.02;                 ///< settling band, fraction
  /// Band on the final value (the seed's MATLAB listing) or on |yf - yi| (MATLAB stepinfo).
  analysis::SettlingBand basis = analysis::SettlingBand::kFinalValue;

  /// Throws std::invalid_argument naming the spec that is out of range.
  void validate() const;
  /// One line per spec in words, e.g. "2 % settling <= 5 s".
  std::string describe(Spec s) const;
  bool active(Spec s) const;
};

/// sigma = 4 / Ts (rad/s): the 2 % settling boundary Re(s) < -sigma (seed eq. 25-27).
double sigmaForSettling(double settlingTime);
/// zeta = -ln(OS) / sqrt(pi^2 + ln^2(OS)) for an overshoot fraction OS in (0, 1) (seed eq. 28-30);
/// 1 for OS = 0.
double dampingForOvershoot(double overshoot);
/// The angle of the zeta boundary from the negative real axis, deg: acos(zeta) (seed eq. 31-32).
double dampingAngleDeg(double zeta);

}  // namespace design
}  // namespace lazo
