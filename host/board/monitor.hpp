#pragma once
/// `lazo monitor`: the board's telemetry from a serial port into a CSV, with the project's one
/// parser (host/telemetry), a live status line, a side file of malformed lines and per-edge
/// metrics at the end.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "firmware/core/board.hpp"
#include "host/board/first_line.hpp"
#include "host/io/atomic_file.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace board {

/// The reject file next to a CSV: "run.csv" -> "run.rejected.txt" (other names get the suffix).
std::string rejectedPathFor(const std::string& csvPath);

/// Bytes in, files out. Parsed lines go to a journal (csvPath + ".part", appended and flushed per
/// line, so a crash leaves every line received there and no half-written CSV); malformed lines go
/// to the reject file as they arrive. finish() writes the final CSV atomically and removes the
/// journal.
class Recorder {
 public:
  /// Opens (truncates) the journal and the reject file; throws std::runtime_error naming the file.
  Recorder(std::string csvPath, std::string rejectedPath);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Feeds bytes that arrived at host time t (s since the first byte). Lines get strictly
  /// increasing times: lines read in one chunk are spaced by kTimeStep, as a CSV of t,r,y,u must
  /// increase in t.
  void feed(const std::string& bytes, double t);
  /// Ends the line in progress, if any, as malformed without parsing it (a partial line: the port
  /// went away or the run ended mid-line).
  void endPartialLine();
  /// Logs a command line sent to the board at host time t (next to the replies).
  void noteSent(const std::string& line, double t);
  uint64_t commandsSent() const { return commandsSent_; }
  /// Ends the partial line, writes the CSV (t,r,y,u) when a line parsed (an earlier CSV of the
  /// same name stays otherwise), removes the journal, and removes the reject file when nothing
  /// was rejected. Idempotent.
  void finish();

  /// Closes and removes the journal and the reject file, writes no CSV (the run never started).
  void discard();

  const telemetry::Telemetry& telemetry() const { return telemetry_; }
  /// The telemetry's checked mode follows the board's own checked lines (Telemetry::trackFormat):
  /// then plain lines and replies without a check are rejected while the board sends checked ones.
  void trackFormat() { telemetry_.trackFormat = true; }
  /// A port opened again: the board behind it (reset by the open, or another one) says its
  /// format anew, so checked mode starts off.
  void reopened() { telemetry_.checkedOnly = false; }
  uint64_t linesReceived() const {
    return telemetry_.records.size() + telemetry_.rejected.size() + partialLines_;
  }
  /// Lines cut off by the end of the recording or of the port (endPartialLine()): in the reject
  /// file, but not counted as malformed (telemetry().rejected): nothing was wrong with them.
  uint64_t partialLines() const { return partialLines_; }
  const std::string& csvPath() const { return csvPath_; }
  const std::string& rejectedPath() const { return rejectedPath_; }
  bool wroteRejected() const {
    return finished_ && (!telemetry_.rejected.empty() || partialLines_ > 0);
  }
  bool wroteCsv() const { return finished_ && !telemetry_.records.empty(); }

  static constexpr double kTimeStep = 1e-6;  ///< s
  static constexpr int kCsvDigits = 10;      ///< significant digits: microseconds over hours

 private:
  void add(telemetry::LineAssembler::Line line, bool complete);

  std::string csvPath_, rejectedPath_, journalPath_;
  std::vector<std::string> createdFolders_;  ///< created for the outputs, the deepest first
  std::FILE* journal_ = nullptr;
  void rejectLine(const std::string& text);
  std::unique_ptr<io::AtomicFile> rejected_;  // renamed into place at finish, if anything
  telemetry::LineAssembler assembler_;
  telemetry::Telemetry telemetry_;
  double lastT_ = -1;
  uint64_t partialLines_ = 0;
  bool finished_ = false;
  uint64_t commandsSent_ = 0;
};

struct MonitorConfig {
  std::string port;                    ///< empty: the first of portGlobs
  std::vector<std::string> portGlobs;  ///< where to look when port is empty
  int baud = int(board::kUartBaud);
  std::string csv = "out/monitor.csv";
  std::string rejected;    ///< empty: rejectedPathFor(csv)
  double duration = 0;     ///< s of host time from opening the port; 0: until Ctrl-C
  uint64_t maxLines = 0;   ///< stop once this many lines arrived (parsed + malformed); 0: no limit
  bool reconnect = false;  ///< reopen a vanished port instead of ending (and wait for it at first)
  /// >= 0: lines read from this descriptor (stdin) are sent to the board as they come, while
  /// the recording goes on; end of file stops only the sending.
  int commandFd = -1;
  /// A board that sends plain lines is switched to checked ones once it talks (`tm checked`),
  /// so that dropped and corrupted lines are counted, and back to plain at the end.
  bool checked = true;
  enum class Status { kAuto, kOn, kOff } status = Status::kAuto;  ///< live line on stderr
};

struct MonitorResult {
  std::string port;
  std::string ended;  ///< "interrupted", "duration", "lines", "port closed (...)"
  uint64_t bytes = 0;
  /// Of those, bytes the port held when it opened and the rest of the line they cut into
  /// (FirstLineGate), recorded nowhere.
  uint64_t droppedAtOpen = 0;
  uint64_t reconnects = 0;
  double seconds = 0;  ///< host s from opening the port to the end
};

/// Runs until Ctrl-C (SIGINT, SIGTERM or SIGHUP), the duration, the line count, or a vanished port
/// (without reconnect); the recorder's files are complete when it returns, also when it throws.
/// Throws std::runtime_error when the port cannot be opened at the start (without reconnect; a
/// bad baud rate is std::invalid_argument), having discarded the recorder: no CSV is written.
MonitorResult runMonitor(const MonitorConfig& config, Recorder& recorder);

}  // namespace board
}  // namespace lazo
