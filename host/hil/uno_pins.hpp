#pragma once
/// The UNO's pins as a foreign image uses them (host/hil/simavr_board): which port bit, timer and
/// compare register an Arduino PWM pin is, and which ADC channel an analog pin is. Data-space
/// addresses of the ATmega328P (its datasheet, "Register Summary").
#include <cstdint>
#include <string>
#include <vector>

namespace lazo {
namespace hil {

struct PwmPin {
  int arduinoPin = 6;
  char port = 'D';         ///< the I/O port of the pin
  uint8_t bit = 6;         ///< its bit in that port
  uint16_t portAddr = 0;   ///< PORTx, data space
  uint16_t ddrAddr = 0;    ///< DDRx
  uint16_t ocrAddr = 0;    ///< OCRnx (the low byte for Timer1)
  uint16_t tccrAAddr = 0;  ///< TCCRnA (its COMnx1 bit connects the pin to the timer)
  uint16_t tccrBAddr = 0;  ///< TCCRnB (WGMn2 / WGM12)
  uint8_t comBit = 0;      ///< COMnx1 in TCCRnA
  int timer = 0;           ///< 0, 1 or 2
  /// simavr 1.6 produces this pin's PWM edges in the Arduino core's mode (Timer0's fast PWM);
  /// Timer1 and Timer2 run phase-correct on the Arduino core, which simavr 1.6 does not simulate,
  /// so the harness applies the mean duty the registers set instead.
  bool simulatedEdges = true;
};

/// The PWM pins of the UNO: 3, 5, 6, 9, 10, 11.
std::vector<int> pwmPinNumbers();
/// Throws std::invalid_argument naming the UNO's PWM pins for any other number.
PwmPin pwmPin(int arduinoPin);

/// "A0".."A5" (or "0".."5") to the ADC channel; throws std::invalid_argument otherwise.
uint8_t analogChannel(const std::string& name);
/// analogChannel for --output-pin, which A1 cannot be (the potentiometer's).
uint8_t outputChannel(const std::string& name);
/// "A2" for channel 2.
std::string analogPinName(uint8_t channel);

/// The duty a PWM pin's registers give while the compare output is connected (COMnx1 set): fast
/// PWM (OCR + 1)/256, phase-correct OCR/255 (Arduino's analogWrite modes); -1 when the compare
/// output is disconnected (the pin is then a plain output, or an input).
double registerDuty(const PwmPin& pin, const uint8_t* data);

}  // namespace hil
}  // namespace lazo
