#pragma once
/// The Arduino UNO as lazo uses it: every board constant in one place (QP's single
/// TICKS_PER_SEC, ArduPilot's board definitions). The core, both HALs, the host tools, the tests
/// and the benchmarks take them from here.
#include <stdint.h>

namespace lazo {
namespace board {

constexpr uint32_t kCpuHz = 16000000;  ///< ATmega328P clock

/// Sample period Ts of the control loop and the telemetry: Timer1 CTC, exactly 100 ms.
constexpr uint16_t kSamplePeriodMs = 100;
constexpr uint32_t kSamplePeriodUs = uint32_t(kSamplePeriodMs) * 1000;
constexpr double kSamplePeriodS = kSamplePeriodMs / 1000.0;

/// Analog inputs: A2 = ADC2 the plant output, A1 = ADC1 the reference potentiometer.
constexpr uint8_t kOutputAdcChannel = 2;
constexpr uint8_t kPotentiometerAdcChannel = 1;
/// ADC: 10 bits, prescaler 128 (125 kHz), 13 ADC clocks a conversion.
constexpr uint16_t kAdcMaxCounts = 1023;
constexpr uint16_t kAdcSteps = kAdcMaxCounts + 1;  ///< a code is V x 1024 / AVcc, floored
constexpr uint16_t kAdcConversionUs = 104;
/// A2 is converted this many times in a row from the sampling instant, and the codes averaged
/// (rounded to a code): ADC noise of s LSB rms comes out as s/2, the sample 312 us later.
constexpr uint8_t kOutputConversions = 4;
/// The code the loop takes from a burst: the sum of its codes divided by their count, rounded (a
/// shift on the AVR). The one formula for the firmware, the host board and the simavr harness.
constexpr uint16_t burstMean(uint16_t sum) {
  return uint16_t((sum + kOutputConversions / 2u) / kOutputConversions);
}
/// A1 is converted after the A2 burst.
constexpr uint32_t kPotentiometerDelayUs = uint32_t(kOutputConversions) * kAdcConversionUs;

/// Digital pins: PWM on pin 6 = PD6 = OC0A, the reference switch on pin 7 = PD7.
constexpr uint8_t kPwmPin = 6;
constexpr uint8_t kSwitchPin = 7;
/// PWM: Timer0 fast PWM, prescaler 64, 256 steps: 976.5625 Hz; commands 0..255.
constexpr uint8_t kPwmMaxCounts = 255;
constexpr uint16_t kPwmSteps = kPwmMaxCounts + 1;  ///< Timer0 counts 0..255: a period is 256 ticks
constexpr uint32_t kPwmPrescaler = 64;
constexpr uint32_t kPwmPeriodCycles = kPwmPrescaler * kPwmSteps;
constexpr double kPwmHz = double(kCpuHz) / kPwmPeriodCycles;

/// AVCC = AREF = the PWM's high level: the loop is ratiometric. Nominal: USB gives 4.75..5.25 V,
/// and every volt the firmware prints is a volt of a 5.00 V supply (scale by Vcc / 5).
constexpr uint16_t kSupplyMillivolts = 5000;
constexpr double kSupplyVolts = kSupplyMillivolts / 1000.0;
/// One ADC step at the nominal supply, V (4.88 mV): code = floor(V / kAdcStepVolts).
constexpr double kAdcStepVolts = kSupplyVolts / kAdcSteps;

/// The supply is measured at start by converting the internal 1.1 V bandgap (ADC mux 14)
/// against AVcc: Vcc = 1.1 V x 1024 / code. The bandgap is 1.0..1.2 V from part to part (the
/// datasheet's spread), so the figure is good to about 10 % uncalibrated; one code is about 22 mV
/// at 5 V (5.00 V reads code 225, printed 5.01 V).
constexpr uint16_t kBandgapMillivolts = 1100;
constexpr uint8_t kBandgapAdcChannel = 14;
constexpr uint16_t supplyMillivoltsFromBandgap(uint16_t code) {
  return code == 0 ? 0xFFFF
                   : uint16_t((uint32_t(kBandgapMillivolts) * kAdcSteps + code / 2) / code);
}

/// Serial: 9600 baud 8N1, 10 bit times a byte.
constexpr uint32_t kUartBaud = 9600;

/// From the sampling instant to the new duty on the pin, on average: the conversions (the A2
/// burst, A1) and half a PWM period until Timer0 loads OCR0A.
constexpr uint32_t kActuationDelayUs = kPotentiometerDelayUs + kAdcConversionUs + 512;

/// The watchdog restarts the board if the loop stops for this long: its interrupt comes half-way
/// (it marks the reset as the watchdog's in the retained RAM, since a bootloader clears MCUSR),
/// the reset at the end.
constexpr uint16_t kWatchdogTimeoutMs = 500;

/// EEPROM and flash of the ATmega328P.
constexpr uint16_t kEepromBytes = 1024;
constexpr uint32_t kFlashBytes = 32768;

}  // namespace board
}  // namespace lazo
