#include "command.hpp"

#include "reference.hpp"
#include "state_feedback.hpp"

namespace lazo {
namespace core {

const char kCommandWords[] LAZO_FLASH =
    "?\0k\0aw\0ref\0u\0auto\0tm\0save\0load\0defaults\0clear\0ctl\0sf\0half";

namespace {

// What each command takes after its word, in CommandId order. Decimal kinds first.
enum Argument : uint8_t {
  kNone,
  kGain,    // K, 4 decimals
  kZero,    // z0, 5 decimals
  kVolts,   // 2 decimals
  kIndex,   // 0..13, an integer
  kQ,       // -32768..32767, an integer
  kTenths,  // the square wave's half period, 1 decimal
  kPi,      // kGain kZero
  kPair,    // kIndex kQ
  kPolicy,
  kFormat,
  kSource,
  kKind,
};
const uint8_t kArguments[] LAZO_FLASH = {kNone, kPi,   kPolicy, kSource, kVolts, kNone, kFormat,
                                         kNone, kNone, kNone,   kNone,   kKind,  kPair, kTenths};
static_assert(sizeof(kArguments) == uint8_t(CommandId::kCount), "one entry per command");

// The words of the name arguments, kPolicy .. kKind; in program memory, read field by field.
const NameTable kArgumentNames[] LAZO_FLASH = {kAntiWindupNames, kTelemetryFormatNames,
                                               kReferenceSourceNames, kControllerKindNames};
static_assert(kKind - kPolicy + 1 == sizeof(kArgumentNames) / sizeof(kArgumentNames[0]),
              "one table per name kind");

// Digits after the point and the range of each number argument, kGain .. kTenths.
struct NumberSpec {
  int32_t lo;
  int32_t hi;
  uint8_t decimals;
};
const NumberSpec kNumbers[] LAZO_FLASH = {
    {1, kMaxGainTimes1e4, 4},                                       // kGain
    {0, 100000, 5},                                                 // kZero
    {0, 500, 2},                                                    // kVolts
    {0, int32_t(sizeof(StateFeedbackConstants) / 2 - 1), 0},        // kIndex
    {-32768, 32767, 0},                                             // kQ
    {kSquareHalfPeriodMinSamples, kSquareHalfPeriodMaxSamples, 1},  // kTenths
};
static_assert(sizeof(kNumbers) / sizeof(kNumbers[0]) == kTenths, "one entry per number kind");

// A number argument of a kind (kGain .. kTenths), range-checked.
CommandError decimal(uint8_t kind, const char* text, uint8_t length, int32_t& value) {
  NumberSpec spec;
  copyFromFlash(&spec, &kNumbers[kind - kGain], sizeof spec);
  if (!parseDecimal(text, length, spec.decimals, value)) return CommandError::kSyntax;
  return value < spec.lo || value > spec.hi ? CommandError::kRange : CommandError::kNone;
}

uint8_t wordLength(const char* text, uint8_t length) {
  uint8_t i = 0;
  while (i < length && text[i] != ' ') ++i;
  return i;
}
}  // namespace

bool LineReader::feed(char c) {
  // LF, CR and CRLF all end a line (the Arduino IDE's Serial Monitor sends any of them): CRLF is
  // a line and an empty one, which the Application skips as a terminal's bare Enter.
  if (c == '\n' || c == '\r') {
    tooLong_ = pending_ > kMaxCommandLine;
    length_ = tooLong_ ? 0 : pending_;
    pending_ = 0;
    return true;
  }
  if (pending_ < kMaxCommandLine) buffer_[pending_] = c;
  if (pending_ < 255) ++pending_;
  return false;
}

bool parseDecimal(const char* text, uint8_t length, uint8_t decimals, int32_t& value) {
  const bool negative = length > 0 && text[0] == '-';
  uint32_t magnitude = 0;
  uint8_t digits = 0;
  uint8_t fraction = 0;
  bool point = false;
  for (uint8_t i = negative; i < length; ++i) {
    const char c = text[i];
    if (c == '.' && !point) {
      point = true;
      continue;
    }
    // At most `decimals` digits after the point and 9 in all: the value stays below 2^31.
    if (c < '0' || c > '9' || ++digits > 9 || (point && ++fraction > decimals)) return false;
    magnitude = magnitude * 10 + uint8_t(c - '0');
  }
  if (digits == 0 || (point && fraction == 0)) return false;
  for (; fraction < decimals; ++fraction) {
    if (magnitude > 214748364) return false;
    magnitude *= 10;
  }
  value = negative ? -int32_t(magnitude) : int32_t(magnitude);
  return true;
}

CommandError parseCommand(const char* line, uint8_t length, Command& out) {
  const uint8_t n = wordLength(line, length);
  const int8_t id = findName(kCommandNames, line, n);
  if (id < 0) return CommandError::kUnknown;
  out.id = CommandId(id);
  const uint8_t kind = uint8_t(hal::flashByte(reinterpret_cast<const char*>(kArguments) + id));
  // Everything after the word and its space; a stray byte anywhere fails the number or name.
  if ((kind == kNone) != (n == length)) return CommandError::kSyntax;
  if (kind == kNone) return CommandError::kNone;
  const char* arg = line + n + 1;
  const uint8_t size = uint8_t(length - n - 1);
  out.b = 0;
  if (kind == kPi || kind == kPair) {
    const uint8_t first = wordLength(arg, size);
    if (first == size) return CommandError::kSyntax;
    const CommandError e = decimal(kind == kPi ? kGain : kIndex, arg, first, out.a);
    if (e != CommandError::kNone) return e;
    return decimal(kind == kPi ? kZero : kQ, arg + first + 1, uint8_t(size - first - 1), out.b);
  }
  if (kind >= kPolicy) {
    const NameTable* table = &kArgumentNames[kind - kPolicy];
    const char* names = hal::flashPointer(&table->names);
    const uint8_t count = uint8_t(hal::flashByte(reinterpret_cast<const char*>(&table->count)));
    const int8_t index = findName(names, count, arg, size);
    out.a = index;
    // "ref fixed" needs the value itself: "ref 2.5".
    if (index >= 0 && !(kind == kSource && index == int8_t(ReferenceSource::kFixed))) {
      return CommandError::kNone;
    }
    if (kind != kSource) return CommandError::kSyntax;
    out.b = 1;
    return decimal(kVolts, arg, size, out.a);
  }
  return decimal(kind, arg, size, out.a);
}

}  // namespace core
}  // namespace lazo
