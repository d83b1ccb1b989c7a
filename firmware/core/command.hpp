#pragma once
/// The bench link's command language: one short line per command, typed in any serial terminal
/// (the Arduino IDE's Serial Monitor included) or sent by `lazo tune` / `lazo step-test`.
/// Parsed here, in the portable core, and fuzzed on the host; executed by the Application after
/// the telemetry line, never between the ADC result and the PWM write.
///
///   ?                     the whole state, as reply lines
///   k <K> <z0>            the PI: C(z) = K (z - z0)/(z - 1), u(k) = u(k-1) + K e(k) - K z0 e(k-1);
///                         K in V/V (0 < K < 4.01, 4 decimals), z0 (0..1, 5 decimals)
///   aw <policy>           anti-windup: none | clamp-state | conditional
///   ctl <controller>      pi | state-feedback, switched without a bump
///   sf <i> <q>            state-feedback constant i (0..13, StateFeedbackConstants' order) in its
///                         fixed-point format; refused while the state feedback runs
///   ref <source|volts>    reference: switch | square | pot | a fixed value 0..5 V
///   half <seconds>        the square wave's half period, 1.0..600.0 s (1 decimal; the seed's 6.0)
///   u <volts>             manual mode: the output held at this value, loop open (step tests)
///   auto                  back to closed loop, bumpless (the integrator starts from the output)
///   tm <format>           telemetry: plain | checked
///   save | load | defaults   settings to EEPROM, from EEPROM, the image's defaults
///   clear                 clears a latched fault
/// Numbers are decimal, optionally signed, with a point and at most the stated digits after it.
/// Words are separated by one space; a line ends with "\n", "\r" or "\r\n" (empty lines are
/// ignored); a line left unended for a second is dropped (Application::kPartialLineSamples).
#include <stdint.h>

#include "names.hpp"

namespace lazo {
namespace core {

enum class CommandId : uint8_t {
  kState,
  kGain,
  kAntiWindup,
  kReference,
  kManual,
  kAuto,
  kTelemetry,
  kSave,
  kLoad,
  kDefaults,
  kClear,
  kController,
  kStateFeedback,
  kHalfPeriod,
  kCount
};

/// Why a line was refused; the reply names it.
enum class CommandError : uint8_t {
  kNone = 0,
  kUnknown,  ///< no such command
  kSyntax,   ///< wrong arguments, or bytes that are not text
  kRange,    ///< a value outside what the controller can hold
  kLong,     ///< longer than kMaxCommandLine
  kBusy,     ///< a save is still being written or was started less than a second ago, the
             ///< state feedback runs (sf); "#err busy N": N lines dropped for want of room
  kNoData,   ///< load: no valid settings in EEPROM
};

constexpr uint8_t kMaxCommandLine = 32;  ///< bytes before the line end
/// The largest K of `k`, x 1e4: K < 1023/255 = 4.0118 V/V fits GainQ15. The host's --gain options
/// take the same range.
constexpr int32_t kMaxGainTimes1e4 = 40117;

/// A parsed command; values are scaled integers.
struct Command {
  CommandId id = CommandId::kState;
  int32_t a = 0;  ///< kGain: K x 1e4; kManual and a fixed kReference: centivolts; kAntiWindup,
                  ///< kReference, kTelemetry, kController: the name's index; kStateFeedback: i;
                  ///< kHalfPeriod: tenths of a second, i.e. samples
  int32_t b = 0;  ///< kGain: z0 x 1e5; kReference: 1 for a fixed value in a; kStateFeedback: q
};

/// Splits received bytes into lines of at most kMaxCommandLine bytes.
class LineReader {
 public:
  /// Feeds one byte; true when it ended a line (then line(), length(), tooLong()).
  bool feed(char c);
  /// Forgets the line being received (a fragment the sender never ended): the next byte starts
  /// a new line.
  void drop() { pending_ = 0; }
  const char* line() const { return buffer_; }
  uint8_t length() const { return length_; }
  bool tooLong() const { return tooLong_; }

 private:
  char buffer_[kMaxCommandLine] = {};
  uint8_t length_ = 0;
  uint8_t pending_ = 0;  ///< bytes of the line being received
  bool tooLong_ = false;
};

/// Parses a line (without its end); kNone with the command in out, or why not (out.id then names
/// the command when it was recognised). Checks every range that does not depend on the running
/// controller.
CommandError parseCommand(const char* line, uint8_t length, Command& out);

/// Parses a decimal number text[0..length) into value x 10^decimals; false for anything else
/// (blanks, signs other than a leading '-', exponents, hex, more than `decimals` digits after
/// the point, more than 9 digits, or a result of 2^31 or more).
bool parseDecimal(const char* text, uint8_t length, uint8_t decimals, int32_t& value);

/// The commands' words in CommandId order ("?", "k", ...).
extern const char kCommandWords[] LAZO_FLASH;
constexpr NameTable kCommandNames{kCommandWords, uint8_t(CommandId::kCount)};

}  // namespace core
}  // namespace lazo
