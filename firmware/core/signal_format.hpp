#pragma once
/// Fixed-point formats of the control core, shared by the ATmega328P and the host.
///
/// The loop runs in converter counts, so it is ratiometric: the PWM high level and the ADC
/// reference are the same 5 V supply on the UNO.
///   AdcCounts   uint16_t  plant output / potentiometer, 0..1023, 1 count = 5 V / 1023 (seed's
///   scale) SignalQ1    int16_t   reference and error in half ADC counts, range +-2046 (+-1023.0
///   counts);
///                         the reference's 2.4 mV step is half the ADC's
///   GainQ15     int16_t   PWM counts per ADC count * 32768, range [-1, 1)
///   StateQ16    int32_t   controller state in PWM counts * 2^16 (= GainQ15 * SignalQ1), so the
///                         PWM count is its high word: no shift on the AVR
///   PwmCounts   int16_t   actuator command, 0..255, 1 count = 5 V / 255 (seed's scale)
#include <stdint.h>

namespace lazo {
namespace core {

constexpr uint16_t kAdcMaxCounts = 1023;
constexpr uint8_t kPwmMaxCounts = 255;
constexpr int kSignalFractionBits = 1;
constexpr int kGainFractionBits = 15;
constexpr int kStateFractionBits = kSignalFractionBits + kGainFractionBits;  // product of the two
constexpr double kFullScaleVolts = 5.0;

/// Volts to SignalQ1 (rounded), for compile-time constants only.
constexpr int16_t voltsToSignalQ1(double volts) {
  return static_cast<int16_t>(volts * kAdcMaxCounts / kFullScaleVolts * (1 << kSignalFractionBits) +
                              (volts >= 0 ? 0.5 : -0.5));
}

/// A controller gain in volts per volt to GainQ15 in PWM counts per ADC count (rounded).
constexpr int16_t voltsPerVoltToGainQ15(double gain) {
  return static_cast<int16_t>(gain * kPwmMaxCounts / kAdcMaxCounts * 32768.0 +
                              (gain >= 0 ? 0.5 : -0.5));
}

/// True if a gain in volts per volt is representable as GainQ15.
constexpr bool fitsGainQ15(double gain) {
  return gain * kPwmMaxCounts / kAdcMaxCounts * 32768.0 < 32767.5 &&
         gain * kPwmMaxCounts / kAdcMaxCounts * 32768.0 >= -32768.5;
}

/// ADC counts to SignalQ1 (exact).
inline int16_t adcToSignalQ1(uint16_t counts) {
  return static_cast<int16_t>(counts << kSignalFractionBits);
}

}  // namespace core
}  // namespace lazo
