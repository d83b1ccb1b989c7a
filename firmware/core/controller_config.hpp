#pragma once
/// Controller constants compiled into the firmware. Defaults: the seed's design (001, eq. 36),
/// C(z) = K (z - z0) / (z - 1), K = 1.5996, z0 = 0.9594, Ts = 100 ms. A header written by
/// `lazo design --emit-header` replaces them when the build defines LAZO_CONTROLLER_HEADER.
#include "signal_format.hpp"

#if defined(LAZO_CONTROLLER_HEADER)
#include LAZO_CONTROLLER_HEADER
#else
namespace lazo {
namespace core {
namespace controller_constants {
constexpr double kGain = 1.5996;  ///< K, volts of u per volt of error
constexpr double kZero = 0.9594;  ///< z0
constexpr int16_t kGainE0Q15 = voltsPerVoltToGainQ15(kGain);
constexpr int16_t kGainE1Q15 = voltsPerVoltToGainQ15(-kGain * kZero);
static_assert(fitsGainQ15(kGain) && fitsGainQ15(-kGain * kZero), "K must stay below 4.01 V/V");
}  // namespace controller_constants
}  // namespace core
}  // namespace lazo
#endif

namespace lazo {
namespace core {
constexpr uint16_t kSamplePeriodMs = 100;  ///< Ts
}  // namespace core
}  // namespace lazo
