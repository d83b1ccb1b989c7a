#pragma once
/// The host's end of the bench link: one command line at a time to a running board (a UNO, or the
/// simulated one behind `lazo hil --pty`), its `#ok` / `#err` reply awaited, the state read with
/// `?`, and the telemetry that arrives meanwhile kept, sample by sample.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "host/board/first_line.hpp"
#include "host/board/serial_port.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace board {

/// A reply's key=value words (telemetry::replyFields).
using ReplyFields = std::map<std::string, std::string>;

/// The board's state as `?` reports it: each state line's fields by its tag ("pi", "loop", ...).
struct BoardState {
  std::map<std::string, ReplyFields> lines;
  /// The field of a line; throws std::runtime_error naming both when the board did not report it.
  const std::string& at(const std::string& tag, const std::string& key) const;
  bool has(const std::string& tag, const std::string& key) const {
    const auto line = lines.find(tag);
    return line != lines.end() && line->second.count(key) > 0;
  }
};

/// The tag of a line of the board's answer to `?` ("fw", "pi", ... "sf").
bool isStateTag(const std::string& tag);

/// What a refusal means and what the command takes, in one phrase ("#err range k" -> "a value
/// out of range: k K z0, K 0.0001..4.0117 V/V ..."); "" for a line that is not a refusal. The
/// firmware names only the error and the command (its flash holds no usage texts).
std::string explainRefusal(const std::string& reply);

/// Whether a "#ok ..." or "#err ..." line is the answer to the command line (by the reply's tag,
/// or the command word an "#err" names): a late answer to an earlier command is not taken for
/// the answer to the next one.
bool replyAnswers(const std::string& command, const std::string& reply);

class BenchLink {
 public:
  /// timeout: wall seconds to wait for each answer. The bytes the port holds now are stale
  /// (FirstLineGate): open the port just before.
  BenchLink(SerialPort& port, double timeout);

  /// Sends line (without its end) and waits for its "#ok ..." reply, which it returns; before
  /// the board has talked, waits for it first (waitForBoard). Throws
  /// std::runtime_error with one line: "the board refused 'k 9 1': #err range k", or "no answer
  /// to 'k 9 1' from P within S s".
  std::string command(const std::string& line);
  /// Sends "?" and collects the state lines (#fw .. #sf).
  BoardState state();
  /// Waits until `samples` telemetry lines more have arrived (throws after the timeout per line).
  void collect(size_t samples);
  /// Waits until the board has sent its `#boot` line or a whole line after the partial one the
  /// open cut into (FirstLineGate: the bytes waiting at the open do not count; a UNO resets when
  /// its port opens and talks again after its bootloader's second; the simulated one starts
  /// with its first client), then drains. Throws std::runtime_error when nothing comes within
  /// the timeout (at least 2.5 s).
  void waitForBoard();
  /// Drops what has arrived so far and what the port still holds (a stale reply of a command
  /// sent before this link existed would otherwise pass for the answer to ours).
  void drain(double seconds = 0.2);

  /// Every telemetry line since the link opened; t = sample index x 100 ms (the board's clock:
  /// the host's would stretch with a paced simulator). With checked lines the index follows the
  /// board's sample numbers, so a lost line leaves a gap in t instead of shifting what follows.
  const std::vector<telemetry::Record>& samples() const { return samples_; }
  /// Samples the board numbered that never arrived whole (a gap in the checked lines' numbers;
  /// a corrupted checked line fails its CRC and is one of them). Plain lines cannot tell.
  uint64_t lostSamples() const { return grid_.lost(); }
  /// Telemetry lines that did not parse (garbled, or cut short), dropped.
  uint64_t rejectedLines() const { return rejected_; }
  /// Every reply that passed its check, without it; t = the sample index x 100 ms, as samples().
  const std::vector<telemetry::LineAssembler::Line>& replies() const { return replies_; }
  /// Every line received, replies included, as "<sample index>\t<text>".
  const std::vector<std::string>& log() const { return log_; }
  /// Bytes dropped as stale at the open (FirstLineGate::dropped).
  size_t droppedAtOpen() const { return gate_.dropped(); }
  /// Called with each telemetry sample as it arrives.
  std::function<void(const telemetry::Record&)> onSample;

 private:
  // Reads for up to timeoutMs; returns the reply lines ('#') completed meanwhile.
  std::vector<std::string> pump(int timeoutMs);
  void send(const std::string& line);

  SerialPort& port_;
  double timeout_;
  FirstLineGate gate_;
  std::string bootVersion_;  // v= of the last #boot line
  telemetry::LineAssembler assembler_;
  std::vector<telemetry::Record> samples_;
  telemetry::SampleGrid grid_;  // places the lines on the board's sample grid
  uint64_t rejected_ = 0;
  std::vector<std::string> log_;
  std::vector<telemetry::LineAssembler::Line> replies_;
};

/// Checked telemetry while it lives (sample numbers and a CRC per line, so that the samples a
/// tool records are counted, not assumed, complete): `tm checked` when the board sends plain
/// lines, `tm plain` again at the end, so that a plotter reading the board afterwards gets the
/// seed's lines. A board that already sends checked lines is left as it is.
class CheckedTelemetry {
 public:
  CheckedTelemetry(BenchLink& link, const BoardState& state);
  /// Switches back now; throws as BenchLink::command does.
  void restore();
  /// Best effort: a board that went away stays as it is.
  ~CheckedTelemetry();
  CheckedTelemetry(const CheckedTelemetry&) = delete;
  CheckedTelemetry& operator=(const CheckedTelemetry&) = delete;

 private:
  BenchLink& link_;
  bool switched_ = false;
};

}  // namespace board
}  // namespace lazo
