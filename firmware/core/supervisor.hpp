#pragma once
/// Sensor and plant supervision: once per sample, after the PWM write, the ADC code of A2 and
/// the PWM count are checked against what the RC ladder can do. A fault latches: the application
/// then drives u to 0 until the `clear` command or a reset.
///
/// Each check is derived from the ladder's response to its input, over the 16 corners of +-20 %
/// parts (docs/reliability.md, "Firmware supervision"; tests/core/supervisor_test.cpp checks the
/// figures against the plant model). y(k) is read at sample k under the input written at k - 1.
///   rail   y within kRailBand codes of a rail while the input of the period before is at least
///          kRailOffset codes (1 V) away from it, kRailSamples samples in a row. From rest, 1 V
///          takes the slowest corner out of the band in 3 samples.
///   still  the input held at 0 or 255 for kStillPeriods periods, the output at least
///          kStillMinHeadroom codes away from that rail at the start, yet its range over the
///          kStillPeriods + 1 samples at most headroom / 256. The ladder moves at least 1.1 % of
///          the headroom in 0.4 s from any state 0..5 V inputs reach (3.3 % from rest).
///   stuck  the same ADC code for kStuckSamples samples (not necessarily in a row) with the
///          output at least kStuckOffset codes (0.5 V) above the input's level, or that far below
///          half of it: at rest the ladder's output lies between its input's level and, with a
///          load across C2 of R1 + R2 or more (DC gain 1/2; 100 kOhm gives 0.835, 47 kOhm 0.70),
///          half of it, and it stays within one code only near where it rests. From rest, an
///          input that moves the resting output 0.5 V moves the slowest corner's output (loaded
///          or not) by one code within 3 samples.
/// Every fault is detected within 1 s of the moment it becomes observable: a sensor stuck at
/// its value while the loop is at rest is, until the input changes.
#include <stdint.h>

namespace lazo {
namespace core {

enum class Fault : uint8_t { kNone, kRail, kStill, kStuck };

class Supervisor {
 public:
  static constexpr uint8_t kRailBand = 4;             ///< codes: 20 mV
  static constexpr uint16_t kRailOffset = 204;        ///< codes: 1 V
  static constexpr uint8_t kRailSamples = 6;          ///< the slowest corner needs 3
  static constexpr uint8_t kStillPeriods = 4;         ///< 0.4 s
  static constexpr uint16_t kStillMinHeadroom = 256;  ///< codes: 1.25 V
  static constexpr uint16_t kStuckOffset = 102;       ///< codes: 0.5 V
  /// The smallest DC gain a legitimately loaded ladder has, 2^-shift: a load of R1 + R2.
  static constexpr uint8_t kStuckMinGainShift = 1;
  static constexpr uint8_t kStuckSamples = 6;  ///< the slowest corner needs 3

  /// This sample's ADC code and the PWM count just written; true when a fault is found now.
  /// Once latched, nothing more is checked until clear().
  __attribute__((noinline)) bool check(uint16_t y, uint8_t u);
  Fault fault() const { return fault_; }
  bool latched() const { return fault_ != Fault::kNone; }
  /// Unlatches and starts every check afresh (the input while latched was 0).
  void clear() { *this = Supervisor(); }

 private:
  Fault fault_ = Fault::kNone;
  uint8_t uPrev_ = 0;  ///< the count written at the previous sample: the plant's input since
  uint8_t railCount_ = 0;
  // Zero is the reset state of every member (no start-up copy of the application): the window's
  // rail and the counted code are stored so that 0 means none.
  uint8_t stillWindow_ = 0;  ///< the rail (0 or 255) of the running window XOR 1; 0: none
  uint8_t stillCount_ = 0;
  uint16_t stillStart_ = 0;
  uint16_t stillMin_ = 0;
  uint16_t stillMax_ = 0;
  uint16_t stuckCodeInverted_ = 0;  ///< ~ the code being counted; 0: none (0xFFFF is no code)
  uint8_t stuckCount_ = 0;
};

}  // namespace core
}  // namespace lazo
