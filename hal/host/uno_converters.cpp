#include "hal/host/uno_converters.hpp"

#include <cmath>

namespace lazo {
namespace hal {
namespace host {

uint16_t adcCode(double volts, double supplyVolts) {
  const double code = std::floor(volts * board::kAdcSteps / supplyVolts);
  if (!(code > 0)) return 0;  // also NaN
  return code > 1023 ? 1023 : static_cast<uint16_t>(code);
}

uint32_t pwmHighCycles(uint8_t counts) {
  if (counts == 0) return 0;
  if (counts == 255) return kPwmPeriodCycles;
  return board::kPwmPrescaler * (uint32_t(counts) + 1u);
}

double pwmMeanVolts(uint8_t counts, double supplyVolts) {
  return supplyVolts * double(pwmHighCycles(counts)) / double(kPwmPeriodCycles);
}

uint16_t bandgapCode(double supplyVolts) {
  return adcCode(board::kBandgapMillivolts / 1000.0, supplyVolts);
}

}  // namespace host
}  // namespace hal
}  // namespace lazo
