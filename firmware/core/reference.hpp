#pragma once
/// Reference sources of the seed's experiment (001, Listing 1).
#include <stdint.h>

#include "board.hpp"
#include "signal_format.hpp"

namespace lazo {
namespace core {

constexpr int16_t kReferenceHighQ1 = voltsToSignalQ1(3.5);  ///< 716.1 ADC counts -> 716.0
constexpr int16_t kReferenceLowQ1 = voltsToSignalQ1(1.0);   ///< 204.6 ADC counts -> 204.5

/// Samples in a half period of the square wave (6 s).
constexpr uint16_t kSquareHalfPeriodSamples = 6000 / board::kSamplePeriodMs;
static_assert(6000 % board::kSamplePeriodMs == 0, "a half period is a whole number of samples");

/// tick mod 120, the sample's place in the 12-s period, without the 580 cycles of the AVR's 32-bit
/// division: 2^8 = 2 x 120 + 16, so each byte of tick above the lowest counts as 16 times its
/// value; folding the sum twice more the same way and subtracting leaves the remainder in a few
/// 8- and 16-bit steps. Other periods divide.
inline uint16_t squarePhaseOf(uint32_t tick) {
  constexpr uint16_t kPeriod = 2 * kSquareHalfPeriodSamples;
  if (kPeriod != 120) return uint16_t(tick % kPeriod);
  uint16_t x =
      uint16_t(16u * (uint16_t(uint8_t(tick >> 8)) + uint8_t(tick >> 16) + uint8_t(tick >> 24)) +
               uint8_t(tick));                     // <= 16 x 765 + 255 = 12,495
  x = uint16_t(16u * (x >> 8) + uint8_t(x));       // <= 16 x 48 + 255 = 1,023
  x = uint16_t(16u * (x >> 8) + uint8_t(x));       // <= 16 x 3 + 255 = 303
  while (x >= kPeriod) x = uint16_t(x - kPeriod);  // twice at most
  return x;
}

/// Square wave: high for the first half period from sample 0, then low, 12-s period. A function
/// of the sample number, so the phase survives a warm reset with the sample count.
inline int16_t squareWaveQ1(uint32_t tick) {
  return squarePhaseOf(tick) >= kSquareHalfPeriodSamples ? kReferenceLowQ1 : kReferenceHighQ1;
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
