#pragma once
/// Reference sources of the seed's experiment (001, Listing 1).
#include <stdint.h>

#include "signal_format.hpp"

namespace lazo {
namespace core {

constexpr int16_t kReferenceHighQ4 = voltsToSignalQ4(3.5);  ///< 716.1 ADC counts
constexpr int16_t kReferenceLowQ4 = voltsToSignalQ4(1.0);   ///< 204.6 ADC counts

/// Square wave: high first, toggled by the scheduler every half period.
class SquareWave {
 public:
  int16_t value() const { return high_ ? kReferenceHighQ4 : kReferenceLowQ4; }
  void toggle() { high_ = !high_; }
  bool isHigh() const { return high_; }

 private:
  bool high_ = true;
};

/// Potentiometer ADC counts 0..1023 to the reference 1..3.5 V (the seed's map()), in SignalQ4:
/// r = 204.6 + 0.5 n ADC counts, so 16 r = 3273.6 + 8 n, rounded to 3274 + 8 n.
inline int16_t potentiometerReferenceQ4(uint16_t counts) {
  if (counts > kAdcMaxCounts) counts = kAdcMaxCounts;
  return static_cast<int16_t>(kReferenceLowQ4 + 8 * int16_t(counts));
}
static_assert(kReferenceLowQ4 + 8 * kAdcMaxCounts == kReferenceHighQ4,
              "the potentiometer's full scale maps onto the square wave's levels");

enum class ReferenceMode : uint8_t {
  kSquareWave,     ///< switch LOW
  kPotentiometer,  ///< switch HIGH
};

}  // namespace core
}  // namespace lazo
