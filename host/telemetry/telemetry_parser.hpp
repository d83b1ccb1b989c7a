#pragma once
/// The one decoder of the firmware's serial output, for the simavr UART, the host-native run and
/// a real serial port. Three kinds of line, terminated by "\r\n" or "\n":
///   telemetry  "r:1.00\ty:0.98\tu:1.23" (volts), or checked:
///              "r:1.00\ty:0.98\tu:1.23\tn:123\tc:4F2A" with the sample number modulo 65536 and
///              a CRC-16/CCITT-FALSE of the bytes before "\tc:" (firmware/core/telemetry.hpp)
///   reply      "#..." (boot line, command acknowledgements, state; firmware/core/application.hpp),
///              in checked mode with the same check as a checked line: "#ok pi k=...\tc:1A2B"
///   empty      skipped (the board ends a line a reset cut short with one)
///   malformed  anything else, kept for the reject log
/// The parser is strict: each value is a decimal with one or two integer digits and exactly two
/// decimals, within the converters' 0..5 V, fields in order, no blanks.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lazo {
namespace telemetry {

struct Record {
  double t = 0;       ///< s: when the line arrived (simulated time, or host time on the bench)
  double r = 0;       ///< V, reference
  double y = 0;       ///< V, plant output
  double u = 0;       ///< V, control
  int sequence = -1;  ///< checked lines: the sample number modulo 65536; -1: a plain line
  /// The line's sample on the board's 0.1 s grid, from 0 at the first line (SampleGrid): lost
  /// checked lines leave gaps; -1: not placed.
  int64_t sample = -1;
};

/// Places telemetry lines on the board's sample grid: a checked line by its sample number (a
/// lost line leaves a gap instead of shifting what follows), a plain line one sample after the
/// line before. The one place where sample numbers are unwrapped.
class SampleGrid {
 public:
  /// The sample index, from 0 at the first line, of a line with this number (-1: plain).
  int64_t place(int sequence);
  /// The board numbers its lines afresh (a cold boot, `tm plain`): the next line follows the
  /// last one by one sample.
  void restart() { last_ = -1; }
  /// Samples skipped between consecutive checked lines: the lines lost.
  uint64_t lost() const { return lost_; }
  /// The last line placed was a checked one (a plain line now would be one cut short).
  bool checked() const { return last_ >= 0; }

 private:
  int64_t next_ = 0;
  int last_ = -1;
  uint64_t lost_ = 0;
};

/// Whether a reply restarts the board's line numbers: the boot line of a cold start (a warm one
/// goes on from the retained sample number), or `#link tm=plain`.
bool restartsNumbering(const std::string& reply);

/// A received line without its terminator and a trailing '\r', if it holds only printable ASCII
/// and tabs (what every line format lazo reads is made of); else nothing, and why says so.
std::optional<std::string> printableLine(const std::string& raw, std::string* why = nullptr);

/// Parses one telemetry line without its terminator (a trailing '\r' is accepted). On failure
/// returns nothing and, if why is given, says what was wrong.
/// requireChecked: a plain line is refused too (in checked mode a plain line is a checked one
/// cut short, e.g. by a newline of line noise).
std::optional<Record> parseLine(const std::string& line, std::string* why = nullptr,
                                bool requireChecked = false);

/// A reply line without its check, and whether it had one.
struct VerifiedReply {
  std::string text;
  bool checked = false;
};
/// A reply line as received (without its terminator): one that ends in a checked line's check
/// ("\tc:" and the CRC-16 of the bytes before it in four upper-case hex digits) comes back
/// without it, checked; one without a check as it is; one whose check does not match (or that
/// holds any other tab), nothing, and why says so.
std::optional<VerifiedReply> verifyReply(const std::string& line, std::string* why = nullptr);

/// A reply line's "key=value" words, e.g. "#pi k=1.5996 z=0.95940 aw=none" -> {k: 1.5996, ...};
/// "tag" holds the first word without '#' ("pi"), "ok" is "1" after "#ok ".
std::map<std::string, std::string> replyFields(const std::string& line);

/// Splits a byte stream into lines. Survives garbage: bytes that are not printable ASCII or tab
/// are kept (for the reject log) but make the line fail to parse; a line longer than kMaxLine
/// without a terminator is cut and reported as malformed.
class LineAssembler {
 public:
  static constexpr size_t kMaxLine = 128;
  struct Line {
    std::string text;  ///< without terminator
    double t = 0;      ///< time of its last byte
  };
  /// Feeds one byte received at time t; returns a completed line, if this byte ended one.
  std::optional<Line> feed(char byte, double t);
  /// The partial line held, if any (at the end of a run it is reported as malformed).
  std::optional<Line> flush();

 private:
  std::string pending_;
  double pendingStart_ = 0;
};

/// Lines split into parsed records, replies and rejected lines, with counts.
struct Telemetry {
  std::vector<Record> records;
  std::vector<LineAssembler::Line> replies;   ///< lines that start with '#'
  std::vector<LineAssembler::Line> rejected;  ///< malformed telemetry lines
  /// The board sends checked lines ("tm checked"): every telemetry line without a valid sequence
  /// number and CRC, and every reply without a valid check, is rejected, so no corrupted line
  /// is taken and noise that forms "#boot" or "#fault" is not counted as a reset or a fault.
  bool checkedOnly = false;
  /// checkedOnly follows the board's own checked lines: on at a checked telemetry line or reply,
  /// off at a checked "#boot" line or "... tm=plain" (the board restarts plain, or was switched
  /// back), and off after kPlainRunLimit plain telemetry lines in a row (a power cycle restarts
  /// it plain with a plain boot line, rejected: formatLosses counts these).
  bool trackFormat = false;
  static constexpr uint64_t kPlainRunLimit = 10;  ///< 1 s of the board's lines
  uint64_t formatLosses = 0;
  /// Replies rejected (in rejected too): a check that does not match, or none in checked mode.
  uint64_t rejectedReplies = 0;
  uint64_t bytes = 0;
  uint64_t checkedLines = 0;  ///< records that carried a sequence number and a valid CRC
  SampleGrid grid;            ///< places the records (Record::sample)
  /// Samples missing between consecutive checked records.
  uint64_t sequenceGaps() const { return grid.lost(); }
  /// Plain records before the first checked one (a tool that switches the board to checked
  /// lines records a few plain ones first): sequenceGaps counts from the first checked record.
  uint64_t plainBeforeChecked = 0;
  /// Why sequenceGaps does not count the lines lost, or "" when every record from the first
  /// checked one on was checked: plain lines carry no sample number, so what the board dropped
  /// is not measured from them.
  std::string whyGapsNotMeasured() const;
  /// "N dropped", and from when they were counted when plain records came first.
  std::string droppedText() const;
  /// The acknowledgements of commands that changed the loop while it ran (a law, its constants,
  /// the reference, the mode, settings loaded, a fault cleared): every "#ok ..." reply but those
  /// of the telemetry format ("#ok link") and of a save.
  std::vector<LineAssembler::Line> loopChanges() const;
  /// What the board said last of one part of its state, from its state lines ("#loop ctl=pi
  /// lim=0..255") and acknowledgements ("#ok loop ..."): "loop ctl=pi lim=0..255", or "" when it
  /// said nothing of it.
  std::string lastSaid(const std::string& tag) const;
  /// A terminated line: parsed into records, kept as a reply (without its check), or kept in
  /// rejected (then why, if given, says why).
  void add(const LineAssembler::Line& line, std::string* why = nullptr);
  /// What was left unterminated when the stream ended: rejected without parsing, since a line
  /// cut inside its last number ("u:1.3" of "u:1.37") would parse.
  void addUnterminated(const LineAssembler::Line& line) { rejected.push_back(line); }
  /// The first reply whose text starts with prefix ("#boot"), or nothing.
  std::optional<LineAssembler::Line> firstReply(const std::string& prefix) const;

 private:
  uint64_t plainRun_ = 0;  // plain telemetry lines rejected in a row while checkedOnly
};

/// A byte stream with the time of each byte, decoded into Telemetry by the one decoder.
struct UartByte {
  double t;
  char byte;
};
Telemetry decode(const std::vector<UartByte>& bytes);

}  // namespace telemetry
}  // namespace lazo
