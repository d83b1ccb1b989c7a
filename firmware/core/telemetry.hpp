#pragma once
/// Telemetry line of the seed (Arduino Serial Plotter format): "r:1.00\ty:0.98\tu:1.23\r\n",
/// volts with two decimals, rounded half up as Arduino's Serial.print(float, 2) does.
///
/// Checked format (TelemetryFormat::kChecked, for lazo's own tools): the same fields, then the
/// sample number modulo 65536 and a CRC-16/CCITT-FALSE (crc16.hpp) of every byte before "\tc:":
///   "r:1.00\ty:0.98\tu:1.23\tn:12345\tc:4F2A\r\n"
/// In checked mode the replies carry the same check after their text ("#ok pi k=1.5995
/// ...\tc:1A2B"). A gap in n is a line that never arrived; a CRC that does not match is a corrupted
/// line.
#include <stdint.h>

namespace lazo {
namespace core {

constexpr uint8_t kPlainLineBytes = 22;  ///< "r:5.00\ty:5.00\tu:5.00\r\n"
constexpr uint8_t kTelemetryLineMax =
    37;  ///< the longest checked line (n = 65535), "\r\n" included

/// SignalQ1 (half ADC counts, 1 count = 5/1023 V) to hundredths of a volt, rounded.
uint16_t centivoltsFromSignalQ1(int16_t q1);
/// ADC counts (5/1023 V) to hundredths of a volt, rounded.
uint16_t centivoltsFromAdc(uint16_t counts);
/// PWM counts (5/255 V) to hundredths of a volt, rounded.
uint16_t centivoltsFromPwm(uint8_t counts);

/// Writes the plain line into out (kTelemetryLineMax bytes), returns its length. Values >= 10 V
/// are clipped to 9.99 (never reached: the signals are 0..5 V).
uint8_t formatTelemetryLine(char* out, uint16_t rCentivolts, uint16_t yCentivolts,
                            uint16_t uCentivolts);
/// The checked line of sample `sequence` (modulo 65536).
uint8_t formatCheckedTelemetryLine(char* out, uint16_t rCentivolts, uint16_t yCentivolts,
                                   uint16_t uCentivolts, uint16_t sequence);
/// The check of a checked line, "\tc:" and the CRC-16 of line..end in four hex digits, appended
/// at end (7 bytes); returns the new end. Checked telemetry and checked replies both carry it.
constexpr uint8_t kLineCheckBytes = 7;
char* appendLineCheck(const char* line, char* end);

}  // namespace core
}  // namespace lazo
