#pragma once
/// The one parser of the firmware's telemetry lines, for the simavr UART, the host-native run and
/// a real serial port: "r:1.00\ty:0.98\tu:1.23" (volts), terminated by "\r\n" or "\n".
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lazo {
namespace telemetry {

struct Record {
  double t = 0;  ///< s: when the line arrived (simulated time, or host time on the bench)
  double r = 0;  ///< V, reference
  double y = 0;  ///< V, plant output
  double u = 0;  ///< V, control
};

/// Parses one line without its terminator (a trailing '\r' is accepted). On failure returns
/// nothing and, if why is given, says what was wrong.
std::optional<Record> parseLine(const std::string& line, std::string* why = nullptr);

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

/// Lines split into parsed records and rejected lines, with counts.
struct Telemetry {
  std::vector<Record> records;
  std::vector<LineAssembler::Line> rejected;
  uint64_t bytes = 0;
  /// A terminated line: parsed into records, or kept in rejected.
  void add(const LineAssembler::Line& line);
  /// What was left unterminated when the stream ended: rejected without parsing, since a line
  /// cut inside its last number ("u:1.3" of "u:1.37") would parse.
  void addUnterminated(const LineAssembler::Line& line) { rejected.push_back(line); }
};

}  // namespace telemetry
}  // namespace lazo
