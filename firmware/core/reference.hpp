#pragma once
/// Reference sources of the seed's experiment (001, Listing 1).
#include <stdint.h>

#include "signal_format.hpp"

namespace lazo {
namespace core {

constexpr int16_t kReferenceHighQ1 = voltsToSignalQ1(3.5);  ///< 716.1 ADC counts -> 716.0
constexpr int16_t kReferenceLowQ1 = voltsToSignalQ1(1.0);   ///< 204.6 ADC counts -> 204.5

/// Square wave: high first, toggled by the scheduler every half period.
class SquareWave {
 public:
  int16_t value() const { return high_ ? kReferenceHighQ1 : kReferenceLowQ1; }
  void toggle() { high_ = !high_; }
  bool isHigh() const { return high_; }

 private:
  bool high_ = true;
};

/// Potentiometer ADC counts 0..1023 to the reference 1..3.5 V (the seed's map()), in SignalQ1:
/// r = 204.6 + 0.5 n ADC counts, so 2 r = 409.2 + n, rounded to 409 + n.
inline int16_t potentiometerReferenceQ1(uint16_t counts) {
  if (counts > kAdcMaxCounts) counts = kAdcMaxCounts;
  return static_cast<int16_t>(kReferenceLowQ1 + int16_t(counts));
}
static_assert(kReferenceLowQ1 + kAdcMaxCounts == kReferenceHighQ1,
              "the potentiometer's full scale maps onto the square wave's levels");

enum class ReferenceMode : uint8_t {
  kSquareWave,     ///< switch LOW
  kPotentiometer,  ///< switch HIGH
};

}  // namespace core
}  // namespace lazo
