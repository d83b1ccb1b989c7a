#pragma once
/// Reference sources of the seed's experiment (001, Listing 1).
#include <stdint.h>

#include "board.hpp"
#include "signal_format.hpp"

namespace lazo {
namespace core {

constexpr int16_t kReferenceHighQ1 = voltsToSignalQ1(3.5);  ///< 716.1 ADC counts -> 716.0
constexpr int16_t kReferenceLowQ1 = voltsToSignalQ1(1.0);   ///< 204.6 ADC counts -> 204.5

/// V: a change of the reference this large or larger is an edge. One threshold for the firmware
/// (the state feedback's integral rests through an edge) and every host report that finds edges
/// (host/analysis/edges: sim, hil, monitor, compare, the dashboard, design's prediction). The
/// potentiometer's noise (a count is 2.4 mV of reference) stays far below it.
constexpr double kEdgeStepVolts = 0.2;

/// Samples in a half period of the square wave: the seed's 6 s by default; a setting
/// (Settings::squareHalfPeriodSamples, the bench link's `half S`) of 1..600 s, for plants slower
/// than the lab's. At Ts = 100 ms a sample is a tenth of a second: the command's and the reply's
/// one decimal.
constexpr uint16_t kSquareHalfPeriodSamples = 6000 / board::kSamplePeriodMs;
constexpr uint16_t kSquareHalfPeriodMinSamples = 1000 / board::kSamplePeriodMs;
constexpr uint16_t kSquareHalfPeriodMaxSamples = 600000u / board::kSamplePeriodMs;
static_assert(6000 % board::kSamplePeriodMs == 0, "a half period is a whole number of samples");
static_assert(board::kSamplePeriodMs == 100, "`half S` takes tenths of a second as samples");

/// The square wave at a place in its period (phase 0..2 x halfPeriod - 1): high for the first
/// half period, then low.
inline int16_t squareLevelQ1(uint16_t phase, uint16_t halfPeriod) {
  return phase >= halfPeriod ? kReferenceLowQ1 : kReferenceHighQ1;
}

/// Square wave: high for the first half period from sample 0, then low. A function of the sample
/// number, so the phase survives a warm reset with the sample count. The firmware divides only
/// when the settings change (Application::applySettings) and then advances the phase a sample at
/// a time (advanceSquarePhase): a 32-bit division costs the AVR about 580 cycles.
inline int16_t squareWaveQ1(uint32_t tick, uint16_t halfPeriod = kSquareHalfPeriodSamples) {
  return squareLevelQ1(uint16_t(tick % (2u * halfPeriod)), halfPeriod);
}

/// The phase `samples` samples later (one, or a few after missed samples: the watchdog ends a
/// longer gap), in 0..2 x halfPeriod - 1; phase + samples stays within 16 bits.
inline uint16_t advanceSquarePhase(uint16_t phase, uint16_t samples, uint16_t halfPeriod) {
  const uint16_t period = uint16_t(2 * halfPeriod);
  phase = uint16_t(phase + samples);
  while (phase >= period) phase = uint16_t(phase - period);
  return phase;
}

/// Potentiometer ADC counts 0..1023 to the reference 1..3.5 V (the seed's map()), in SignalQ1:
/// r = 204.6 + 0.5 n ADC counts, so 2 r = 409.2 + n, rounded to 409 + n.
inline int16_t potentiometerReferenceQ1(uint16_t counts) {
  if (counts > kAdcMaxCounts) counts = kAdcMaxCounts;
  return static_cast<int16_t>(kReferenceLowQ1 + int16_t(counts));
}
static_assert(kReferenceLowQ1 + kAdcMaxCounts == kReferenceHighQ1,
              "the potentiometer's full scale maps onto the square wave's levels");

}  // namespace core
}  // namespace lazo
