#include "host/design/specs.hpp"

#include <cmath>
#include <stdexcept>

#include "host/text/number_format.hpp"

namespace lazo {
namespace design {

namespace {
constexpr double kPi = 3.14159265358979323846;

using text::formatNumber;
}  // namespace

const char* specKey(Spec s) {
  switch (s) {
    case Spec::kSettling:
      return "settling";
    case Spec::kOvershoot:
      return "overshoot";
    case Spec::kSteadyState:
      return "steady_state";
    case Spec::kPhaseMargin:
      return "phase_margin";
    case Spec::kGainMargin:
      return "gain_margin";
    case Spec::kPeakControl:
      return "peak_control";
  }
  return "?";
}

void Specs::validate() const {
  if (!(settlingTime > 0) || !std::isfinite(settlingTime)) {
    throw std::invalid_argument("specs: the settling time must be positive, got " +
                                formatNumber(settlingTime) + " s");
  }
  if (!(overshoot >= 0 && overshoot < 1)) {
    throw std::invalid_argument("specs: the overshoot must be in [0, 100) %, got " +
                                formatNumber(100 * overshoot) + " %");
  }
  if (!(phaseMargin >= -180 && phaseMargin < 180)) {
    throw std::invalid_argument("specs: the phase margin must be in [-180, 180) deg");
  }
  if (!std::isfinite(gainMarginDb)) {
    throw std::invalid_argument("specs: the gain margin must be finite (dB)");
  }
  if (peakControl && !(*peakControl > 0)) {
    throw std::invalid_argument("specs: the peak control must be positive, got " +
                                formatNumber(*peakControl) + " V");
  }
  if (!(stepAmplitude != 0) || !std::isfinite(stepAmplitude)) {
    throw std::invalid_argument("specs: the step amplitude must be non-zero and finite");
  }
  if (!(band > 0 && band < 1))
    throw std::invalid_argument("specs: the settling band must be in (0, 1)");
}

bool Specs::active(Spec s) const {
  if (s == Spec::kPeakControl) return peakControl.has_value();
  if (s == Spec::kSteadyState) return zeroSteadyStateError;
  return true;
}

std::string Specs::describe(Spec s) const {
  switch (s) {
    case Spec::kSettling:
      return formatNumber(100 * band) + " % settling <= " + formatNumber(settlingTime) + " s";
    case Spec::kOvershoot:
      return "overshoot < " + formatNumber(100 * overshoot) + " %";
    case Spec::kSteadyState:
      return zeroSteadyStateError ? "zero steady-state error" : "steady-state error: any";
    case Spec::kPhaseMargin:
      return "phase margin > " + formatNumber(phaseMargin) + " deg";
    case Spec::kGainMargin:
      return "gain margin > " + formatNumber(gainMarginDb) + " dB";
    case Spec::kPeakControl:
      return peakControl ? "peak control <= " + formatNumber(*peakControl) + " V for a " +
                               formatNumber(stepAmplitude) + " V step"
                         : "peak control: any";
  }
  return "?";
}

double sigmaForSettling(double settlingTime) {
  return 4.0 / settlingTime;
}

double dampingForOvershoot(double overshoot) {
  if (overshoot <= 0) return 1.0;
  const double l = std::log(overshoot);
  return -l / std::sqrt(kPi * kPi + l * l);
}

double dampingAngleDeg(double zeta) {
  return std::acos(zeta) * 180.0 / kPi;
}

}  // namespace design
}  // namespace lazo
