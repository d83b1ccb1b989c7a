#include "host/hil/uno_pins.hpp"

#include <stdexcept>

#include "firmware/core/board.hpp"

namespace lazo {
namespace hil {

namespace {

constexpr uint16_t kPortB = 0x25, kDdrB = 0x24, kPortD = 0x2b, kDdrD = 0x2a;
constexpr uint16_t kTccr0a = 0x44, kTccr0b = 0x45, kOcr0a = 0x47, kOcr0b = 0x48;
constexpr uint16_t kTccr1a = 0x80, kTccr1b = 0x81, kOcr1al = 0x88, kOcr1bl = 0x8a;
constexpr uint16_t kTccr2a = 0xb0, kTccr2b = 0xb1, kOcr2a = 0xb3, kOcr2b = 0xb4;
constexpr uint8_t kComA1 = 1 << 7, kComB1 = 1 << 5;

}  // namespace

std::vector<int> pwmPinNumbers() {
  return {3, 5, 6, 9, 10, 11};
}

PwmPin pwmPin(int n) {
  //            pin port bit  PORTx  DDRx   OCR      TCCRnA   TCCRnB   COM     timer edges
  switch (n) {
    case 3:
      return {3, 'D', 3, kPortD, kDdrD, kOcr2b, kTccr2a, kTccr2b, kComB1, 2, false};
    case 5:
      return {5, 'D', 5, kPortD, kDdrD, kOcr0b, kTccr0a, kTccr0b, kComB1, 0, true};
    case 6:
      return {6, 'D', 6, kPortD, kDdrD, kOcr0a, kTccr0a, kTccr0b, kComA1, 0, true};
    case 9:
      return {9, 'B', 1, kPortB, kDdrB, kOcr1al, kTccr1a, kTccr1b, kComA1, 1, false};
    case 10:
      return {10, 'B', 2, kPortB, kDdrB, kOcr1bl, kTccr1a, kTccr1b, kComB1, 1, false};
    case 11:
      return {11, 'B', 3, kPortB, kDdrB, kOcr2a, kTccr2a, kTccr2b, kComA1, 2, false};
    default:
      throw std::invalid_argument("--pwm-pin: " + std::to_string(n) +
                                  " is not a PWM pin of the UNO (3, 5, 6, 9, 10, 11)");
  }
}

uint8_t analogChannel(const std::string& name) {
  std::string digits = name;
  if (!digits.empty() && (digits[0] == 'A' || digits[0] == 'a')) digits = digits.substr(1);
  if (digits.size() != 1 || digits[0] < '0' || digits[0] > '5') {
    throw std::invalid_argument("--output-pin: '" + name +
                                "' is not an analog pin of the UNO (A0..A5)");
  }
  return uint8_t(digits[0] - '0');
}

uint8_t outputChannel(const std::string& name) {
  const uint8_t channel = analogChannel(name);
  if (channel == 1) {
    throw std::invalid_argument(
        "--output-pin: A1 is the potentiometer's; the plant's output "
        "goes on A0 or A2..A5");
  }
  return channel;
}

std::string analogPinName(uint8_t channel) {
  return "A" + std::to_string(channel);
}

double registerDuty(const PwmPin& pin, const uint8_t* data) {
  const uint8_t tccrA = data[pin.tccrAAddr], tccrB = data[pin.tccrBAddr];
  if (!(tccrA & pin.comBit)) return -1;
  const unsigned ocr = data[pin.ocrAddr];
  // Fast PWM: WGM1:0 = 3 (Timers 0 and 2), WGM12 with WGM10 (Timer 1, 8 bit); else phase correct.
  const bool fast = pin.timer == 1 ? (tccrB & (1 << 3)) && (tccrA & 1) : (tccrA & 3) == 3;
  return fast ? (ocr + 1) / double(board::kPwmSteps) : ocr / double(board::kPwmMaxCounts);
}

}  // namespace hil
}  // namespace lazo
