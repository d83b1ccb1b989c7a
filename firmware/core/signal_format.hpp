#pragma once
/// Fixed-point formats of the control core, shared by the ATmega328P and the host.
///
/// The loop runs in converter counts, so it is ratiometric: the PWM high level and the ADC
/// reference are the same 5 V supply on the UNO.
///
// clang-format off
///   format      type      meaning                                          range
///   AdcCounts   uint16_t  plant output, potentiometer; 1 = 5 V / 1023       0..1023
///   SignalQ1    int16_t   reference, error: half ADC counts                  -2046..2046
///                         (the reference's 2.4 mV step is half the ADC's)
///   GainQ15     int16_t   PWM counts per ADC count, times 2^15               -32768..32767
///                         (K = 1.5996 V/V is 13065)
///   StateQ16    int32_t   PI state: PWM counts times 2^16 = GainQ15 x        bounded, see
///                         SignalQ1, so the PWM count is its high word        DifferenceEquation
///   PwmCounts   uint8_t   actuator command; 1 = 5 V / 255                    0..255
// clang-format on
/// The scales 5/1023 and 5/255 V per count are the seed's (Listing 1: y * 5 / 1023 and
/// u * 255 / 5); the UNO's true transfer is in hal/host/uno_converters.hpp.
#include <stdint.h>

#include "board.hpp"

namespace lazo {
namespace core {

constexpr uint16_t kAdcMaxCounts = board::kAdcMaxCounts;
constexpr uint8_t kPwmMaxCounts = board::kPwmMaxCounts;
constexpr int kSignalFractionBits = 1;
constexpr int kGainFractionBits = 15;
constexpr int kStateFractionBits = kSignalFractionBits + kGainFractionBits;  // product of the two
constexpr double kFullScaleVolts = board::kSupplyVolts;

/// Volts to SignalQ1 (rounded), for compile-time constants only.
constexpr int16_t voltsToSignalQ1(double volts) {
  return static_cast<int16_t>(volts * kAdcMaxCounts / kFullScaleVolts * (1 << kSignalFractionBits) +
                              (volts >= 0 ? 0.5 : -0.5));
}

/// A controller gain in volts per volt, in GainQ15 units (not rounded).
constexpr double gainQ15Units(double gain) {
  return gain * kPwmMaxCounts / kAdcMaxCounts * 32768.0;
}

/// True if a gain in volts per volt is representable as GainQ15 (|K| below about 4.01 V/V).
/// False for NaN.
constexpr bool fitsGainQ15(double gain) {
  return gainQ15Units(gain) < 32767.5 && gainQ15Units(gain) >= -32768.5;
}

/// A gain in volts per volt to GainQ15 (rounded); out-of-range gains saturate, so check
/// fitsGainQ15() first where that matters.
constexpr int16_t voltsPerVoltToGainQ15(double gain) {
  return !(gainQ15Units(gain) < 32767.5)
             ? int16_t(32767)
             : (!(gainQ15Units(gain) >= -32768.5)
                    ? int16_t(-32768)
                    : static_cast<int16_t>(gainQ15Units(gain) + (gain >= 0 ? 0.5 : -0.5)));
}

/// GainQ15 back to volts per volt.
constexpr double gainQ15ToVoltsPerVolt(int16_t q15) {
  return q15 / 32768.0 * kAdcMaxCounts / kPwmMaxCounts;
}

/// ADC counts to SignalQ1 (exact).
inline int16_t adcToSignalQ1(uint16_t counts) {
  return static_cast<int16_t>(counts << kSignalFractionBits);
}

/// Centivolts 0..500 (the bench link's `ref` and `u`) to SignalQ1, round(c x 2046 / 500), and
/// to PWM counts, round(c x 255 / 500), as 16 x 16-bit products whose high word is the result
/// (the AVR has no divider): equal to the divisions for every input in range
/// (tests/core/telemetry_test.cpp).
inline int16_t centivoltsToSignalQ1(uint16_t centivolts) {
  return int16_t(4 * centivolts + uint16_t((uint32_t(centivolts) * 6029u + 32885u) >> 16));
}
inline uint8_t centivoltsToPwm(uint16_t centivolts) {
  return uint8_t((uint32_t(centivolts) * 33422u + 33380u) >> 16);
}

}  // namespace core
}  // namespace lazo
