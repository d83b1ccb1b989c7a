#include "host/board/monitor.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include "firmware/core/reply_tags.hpp"
#include "host/board/recorded_controller.hpp"
#include "host/board/serial_port.hpp"
#include "host/cli/options.hpp"
#include "host/io/atomic_file.hpp"
#include "host/io/stop_signal.hpp"
#include "host/telemetry/csv.hpp"

namespace lazo {
namespace board {

namespace {

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Where to keep a journal left behind: "run.csv.part" -> "run.recovered.csv".
std::string recoveredName(const std::string& journal) {
  std::string csv = journal.substr(0, journal.size() - std::string(".part").size());
  if (endsWith(csv, ".csv")) csv.erase(csv.size() - 4);
  return csv + ".recovered.csv";
}

// The journal is created, never truncated or followed: one left by a crashed run holds the only
// copy of its lines, so it is refused rather than overwritten.
std::FILE* createJournal(const std::string& path) {
  io::createFolders(std::filesystem::path(path).parent_path().string());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0 && errno == EEXIST) {
    throw std::runtime_error(path +
                             " is left from an interrupted run (the lines it recorded, "
                             "CSV t,r,y,u,k): keep them with `mv " +
                             path + " " + recoveredName(path) + "` or remove it, then run again");
  }
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::FILE* f = ::fdopen(fd, "w");
  if (!f) {
    ::close(fd);
    ::unlink(path.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
  return f;
}

// C-style escapes, so the reject file is readable text and still holds every byte received.
std::string escaped(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20 || c > 0x7e) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out;
}

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  return buf;
}

class StatusLine {
 public:
  explicit StatusLine(MonitorConfig::Status mode) {
    const bool tty = ::isatty(STDERR_FILENO);
    on_ = mode == MonitorConfig::Status::kOn || (mode == MonitorConfig::Status::kAuto && tty);
    inPlace_ = tty;
  }
  void show(double t, const Recorder& recorder, bool force = false) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    const auto every = inPlace_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(1000);
    if (!force && now - last_ < every) return;
    last_ = now;
    const auto& records = recorder.telemetry().records;
    char buf[160];
    if (records.empty()) {
      std::snprintf(buf, sizeof buf, "t %8.1f s  waiting for telemetry  lines %llu  malformed %zu",
                    t, static_cast<unsigned long long>(recorder.linesReceived()),
                    recorder.telemetry().rejected.size());
    } else {
      const auto& r = records.back();
      std::snprintf(buf, sizeof buf,
                    "t %8.1f s  r %5.2f V  y %5.2f V  u %5.2f V  lines %llu  malformed %zu", t, r.r,
                    r.y, r.u, static_cast<unsigned long long>(recorder.linesReceived()),
                    recorder.telemetry().rejected.size());
    }
    std::fprintf(stderr, inPlace_ ? "\r%s\033[K" : "%s\n", buf);
    shown_ = true;
  }
  void note(const std::string& text) {
    endLine();
    std::fprintf(stderr, "lazo monitor: %s\n", text.c_str());
  }
  void endLine() {
    if (on_ && inPlace_ && shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }

 private:
  bool on_ = false, inPlace_ = false, shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

std::string rejectedPathFor(const std::string& csvPath) {
  if (endsWith(csvPath, ".csv")) return csvPath.substr(0, csvPath.size() - 4) + ".rejected.txt";
  return csvPath + ".rejected.txt";
}

Recorder::Recorder(std::string csvPath, std::string rejectedPath)
    : csvPath_(std::move(csvPath)),
      rejectedPath_(rejectedPath.empty() ? rejectedPathFor(csvPath_) : std::move(rejectedPath)),
      journalPath_(csvPath_ + ".part") {
  if (csvPath_.empty()) throw std::invalid_argument("the CSV path is empty");
  cli::requireDistinctOutputs(
      {{"--csv", csvPath_}, {"--rejected", rejectedPath_}, {"the journal", journalPath_}});
  // What this run creates, so that a run that never starts leaves no empty folder behind.
  createdFolders_ = io::missingFolders(rejectedPath_);
  for (const auto& folder : io::missingFolders(journalPath_)) {
    if (std::find(createdFolders_.begin(), createdFolders_.end(), folder) == createdFolders_.end())
      createdFolders_.push_back(folder);
  }
  // The deepest first: a folder is removed only after the ones inside it.
  std::sort(createdFolders_.begin(), createdFolders_.end(),
            [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  try {
    rejected_ = std::make_unique<io::AtomicFile>(rejectedPath_);
    journal_ = createJournal(journalPath_);
  } catch (...) {
    rejected_.reset();
    io::removeEmptyFolders(createdFolders_);
    throw;
  }
  std::fprintf(journal_, "t,r,y,u,k\n");
  std::fflush(journal_);
  rejected_->write(
      "# lines that did not parse: host time (s), reason, the line with C escapes;\n"
      "# the board's replies (lines that start with '#') as '# reply TIME TEXT'\n");
}

Recorder::~Recorder() {
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; the journal stays behind with every line received.
  }
}

void Recorder::add(telemetry::LineAssembler::Line line, bool complete) {
  line.t = std::max(line.t, lastT_ + kTimeStep);
  lastT_ = line.t;
  const size_t before = telemetry_.records.size();
  std::string why = "partial line: no line end before the port closed";
  if (complete) {
    if (line.text.empty() || line.text == "\r") return;  // carries nothing (after a reset)
    const size_t replies = telemetry_.replies.size();
    telemetry_.add(line, &why);
    if (telemetry_.replies.size() > replies) {
      // The board's replies (boot line, acknowledgements, state): kept, beside the telemetry.
      rejectLine("# reply " + seconds(line.t) + "\t" + escaped(telemetry_.replies.back().text));
      return;
    }
    if (telemetry_.records.size() > before) {
      const auto& r = telemetry_.records.back();
      std::fprintf(journal_, "%.6f,%.2f,%.2f,%.2f,%lld\n", r.t, r.r, r.y, r.u,
                   static_cast<long long>(r.sample));
      std::fflush(journal_);
      return;
    }
  } else {
    // Never parsed: "u:1.3" cut from "u:1.37" would pass for a number.
    ++partialLines_;
  }
  rejectLine(seconds(line.t) + "\t" + why + "\t" + escaped(line.text));
}

void Recorder::rejectLine(const std::string& text) {
  rejected_->write(text + "\n");
}

void Recorder::feed(const std::string& bytes, double t) {
  if (finished_) throw std::logic_error("Recorder::feed after finish");
  telemetry_.bytes += bytes.size();
  for (char c : bytes) {
    if (auto line = assembler_.feed(c, t)) add(*line, true);
  }
}

void Recorder::noteSent(const std::string& line, double t) {
  if (finished_) return;
  ++commandsSent_;
  rejectLine("# sent " + seconds(std::max(t, 0.0)) + "\t" + escaped(line));
}

void Recorder::endPartialLine() {
  if (finished_) return;
  if (auto line = assembler_.flush()) add(*line, false);
}

void Recorder::discard() {
  if (finished_) return;
  finished_ = true;
  rejected_.reset();  // its temporary goes; a previous run's reject file stays
  std::fclose(journal_);
  journal_ = nullptr;
  ::unlink(journalPath_.c_str());  // created by this run (O_EXCL)
  io::removeEmptyFolders(createdFolders_);
}

void Recorder::finish() {
  if (finished_) return;
  endPartialLine();
  finished_ = true;
  std::fclose(journal_);
  journal_ = nullptr;
  if (!telemetry_.records.empty()) {
    telemetry::Table table = telemetry::recordsToTable(telemetry_.records, true);
    table.comments = controllerComments(recordedControllers(telemetry_.replies));
    telemetry::writeCsv(csvPath_, table, kCsvDigits);
  }
  ::unlink(journalPath_.c_str());
  if (!telemetry_.rejected.empty() || partialLines_ > 0 || !telemetry_.replies.empty() ||
      commandsSent_ > 0) {
    rejected_->commit();
  }
  rejected_.reset();
  if (telemetry_.records.empty()) io::removeEmptyFolders(createdFolders_);
}

namespace {

using Clock = std::chrono::steady_clock;

double secondsOf(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

/// One run of runMonitor: the port (opened again after it vanished, with reconnect), the commands
/// typed, and the board's format and state, asked anew at each opening and after each reset.
class MonitorRun {
 public:
  MonitorRun(const MonitorConfig& config, Recorder& recorder)
      : config_(config), recorder_(recorder), status_(config.status) {}
  /// Opens the port (with reconnect, one not there yet is waited for); throws having discarded
  /// the recorder.
  void openFirst();
  /// Records until one of the ends; the recorder's files are complete when it returns or throws.
  MonitorResult record(const io::StopOnSignal& signals);

 private:
  void openPort();
  bool reopen();
  bool sendLine(const std::string& line);
  void sendTyped();
  bool ended(const io::StopOnSignal& signals);
  bool step(const io::StopOnSignal& signals);
  void received();
  void noteResets();
  void askBoard();
  double elapsed() const { return haveFirstByte_ ? secondsOf(Clock::now() - firstByte_) : 0.0; }

  const MonitorConfig& config_;
  Recorder& recorder_;
  StatusLine status_;
  MonitorResult result_;
  std::unique_ptr<SerialPort> port_;
  FirstLineGate gate_;  // per opening: what the port held, and the line it cut into, are dropped
  bool everOpened_ = false;
  Clock::time_point start_;
  bool haveFirstByte_ = false;
  Clock::time_point firstByte_;
  std::string chunk_, typed_;
  int commandFd_ = config_.commandFd;
  // Checked telemetry: decided on the first line of each opening and after each reset (a UNO
  // resets when its port opens and comes back plain unless it saved checked lines).
  size_t recordsAtOpen_ = 0, repliesSeen_ = 0;
  bool formatDecided_ = !config_.checked, switchedToChecked_ = false;
  // The board's state ("?"), asked on the first line of each opening and after each reset, so
  // that the recording names the controller it ran (a board that was running when the port
  // opened prints it no more; recorded_controller.hpp).
  size_t recordsAtState_ = 0;
  bool stateAsked_ = false;
  // Checked lines only while the board sends them: plain lines and unchecked replies then are
  // rejected and counted, so that noise forming "#boot" or "#fault" counts no reset or fault.
  uint64_t formatLosses_ = 0;
};

void MonitorRun::openPort() {
  port_ = std::make_unique<SerialPort>(result_.port, config_.baud);
  gate_ = FirstLineGate(port_->takeWaiting());
  result_.bytes += gate_.dropped();
  result_.droppedAtOpen += gate_.dropped();
}

void MonitorRun::openFirst() {
  std::string note;
  try {
    result_.port = config_.port.empty() ? choosePort(config_.portGlobs, &note) : config_.port;
    if (!note.empty()) status_.note(note);
    try {
      openPort();
    } catch (const std::runtime_error& e) {
      // Only a port that is not there yet is worth waiting for; a file that is no tty is not.
      if (!config_.reconnect || ::access(result_.port.c_str(), F_OK) == 0) throw;
      status_.note(std::string(e.what()) + "; waiting for it (--reconnect)");
    }
  } catch (...) {
    // Nothing was received: leave an earlier CSV of the same name alone.
    recorder_.discard();
    throw;
  }
}

// Reconnecting: a UNO unplugged and plugged in comes back under the same name (usually).
bool MonitorRun::reopen() {
  try {
    openPort();
    if (everOpened_) ++result_.reconnects;
    status_.note((everOpened_ ? "reopened " : "opened ") + result_.port);
    everOpened_ = true;
    recordsAtOpen_ = recordsAtState_ = recorder_.telemetry().records.size();
    formatDecided_ = !config_.checked;
    stateAsked_ = false;
    recorder_.reopened();
    return true;
  } catch (const std::exception&) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return false;
  }
}

bool MonitorRun::sendLine(const std::string& line) {
  std::string why;
  if (!port_->write(line + "\n", 500, &why)) {
    status_.note("cannot send '" + line + "': " + why);
    return false;
  }
  recorder_.noteSent(line, elapsed());
  return true;
}

// Commands typed (or piped) while recording: whole lines to the board, each logged. Sent once
// the board has talked (a whole line since the open): a UNO resets when its port opens and its
// bootloader listens for a second, and the simulated one starts with its first client, so
// earlier bytes would meet a UART not yet enabled.
void MonitorRun::sendTyped() {
  if (commandFd_ < 0 || !port_ || !gate_.talked()) return;
  char buf[256];
  const ssize_t n = ::read(commandFd_, buf, sizeof buf);
  if (n == 0) commandFd_ = -1;  // end of input: go on recording
  if (n > 0) typed_.append(buf, size_t(n));
  for (size_t end; (end = typed_.find('\n')) != std::string::npos;) {
    std::string line = typed_.substr(0, end);
    typed_.erase(0, end + 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    sendLine(line);
  }
}

bool MonitorRun::ended(const io::StopOnSignal& signals) {
  if (signals.raised()) {
    result_.ended = std::string("interrupted by ") + io::StopOnSignal::name();
    return true;
  }
  if (config_.duration > 0 && secondsOf(Clock::now() - start_) >= config_.duration) {
    result_.ended = "duration";
    return true;
  }
  // Also after a vanished port: its partial last line may have been the one that counts.
  if (config_.maxLines > 0 && recorder_.linesReceived() >= config_.maxLines) {
    result_.ended = "lines";
    return true;
  }
  return false;
}

// A reset brings the board back in its saved format: decided again after its boot line.
void MonitorRun::noteResets() {
  const auto& records = recorder_.telemetry().records;
  const auto& replies = recorder_.telemetry().replies;
  for (; repliesSeen_ < replies.size(); ++repliesSeen_) {
    if (replies[repliesSeen_].text.rfind("#" LAZO_TAG_BOOT, 0) != 0) continue;
    // Asked at the first record after the boot line, which may have come in this chunk.
    const double bootT = replies[repliesSeen_].t;
    stateAsked_ = false;
    recordsAtState_ =
        size_t(std::partition_point(records.begin(), records.end(),
                                    [&](const telemetry::Record& r) { return r.t < bootT; }) -
               records.begin());
    if (config_.checked) {
      formatDecided_ = false;
      recordsAtOpen_ = records.size();
    }
  }
  // Plain lines for a second where checked ones were due, without a checked boot line (a power
  // cycle's is plain): decided again too.
  if (recorder_.telemetry().formatLosses != formatLosses_) {
    formatLosses_ = recorder_.telemetry().formatLosses;
    formatDecided_ = !config_.checked;
    recordsAtOpen_ = records.size();
  }
}

void MonitorRun::askBoard() {
  const auto& records = recorder_.telemetry().records;
  if (!formatDecided_ && records.size() > recordsAtOpen_) {
    formatDecided_ = true;
    if (records.back().sequence < 0 && sendLine("tm checked")) switchedToChecked_ = true;
  }
  if (!stateAsked_ && records.size() > recordsAtState_) {
    stateAsked_ = true;  // once: a port that refused it would refuse it again
    sendLine("?");
  }
}

void MonitorRun::received() {
  result_.bytes += chunk_.size();
  const size_t dropped = gate_.dropped();
  chunk_ = gate_.pass(chunk_);
  result_.droppedAtOpen += gate_.dropped() - dropped;
  if (chunk_.empty()) return;
  const auto now = Clock::now();
  if (!haveFirstByte_) {
    haveFirstByte_ = true;
    firstByte_ = now;
  }
  recorder_.feed(chunk_, secondsOf(now - firstByte_));
  chunk_.clear();
  noteResets();
  askBoard();
  status_.show(secondsOf(now - firstByte_), recorder_);
}

// One read of the port (or one attempt to reopen it); false when the run ends.
bool MonitorRun::step(const io::StopOnSignal& signals) {
  sendTyped();
  if (ended(signals)) return false;
  if (!port_ && !reopen()) return true;
  std::string why;
  const auto state = port_->read(chunk_, 100, &why);
  if (state == SerialPort::Status::kData) {
    received();
  } else if (state == SerialPort::Status::kVanished) {
    recorder_.endPartialLine();
    port_.reset();
    if (!config_.reconnect) {
      result_.ended = "port closed (" + why + ")";
      return false;
    }
    status_.note(result_.port + " vanished (" + why + "); waiting for it to come back");
  } else {
    status_.show(elapsed(), recorder_);
  }
  return true;
}

MonitorResult MonitorRun::record(const io::StopOnSignal& signals) {
  everOpened_ = port_ != nullptr;
  start_ = Clock::now();
  recorder_.trackFormat();
  // Non-blocking for the run only: a terminal's stdin stays shared with the shell.
  struct Flags {
    int fd, saved;
    ~Flags() {
      if (fd >= 0) ::fcntl(fd, F_SETFL, saved);
    }
  } restore{commandFd_, commandFd_ >= 0 ? ::fcntl(commandFd_, F_GETFL) : 0};
  if (commandFd_ >= 0) ::fcntl(commandFd_, F_SETFL, restore.saved | O_NONBLOCK);
  try {
    while (step(signals)) {
    }
  } catch (...) {
    status_.endLine();
    recorder_.finish();
    throw;
  }
  if (switchedToChecked_ && port_) sendLine("tm plain");
  status_.show(elapsed(), recorder_, true);
  status_.endLine();
  result_.seconds = secondsOf(Clock::now() - start_);
  recorder_.finish();
  return result_;
}

}  // namespace

MonitorResult runMonitor(const MonitorConfig& config, Recorder& recorder) {
  MonitorRun run(config, recorder);
  run.openFirst();
  io::StopOnSignal signals;  // Ctrl-C ends the run; the previous handlers come back after
  return run.record(signals);
}

}  // namespace board
}  // namespace lazo
