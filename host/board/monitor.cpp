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

MonitorResult runMonitor(const MonitorConfig& config, Recorder& recorder) {
  using Clock = std::chrono::steady_clock;
  MonitorResult result;
  std::string note;
  StatusLine status(config.status);
  std::unique_ptr<SerialPort> port;
  FirstLineGate gate;  // per opening: what the port held, and the line it cut into, are dropped
  try {
    result.port = config.port.empty() ? choosePort(config.portGlobs, &note) : config.port;
    if (!note.empty()) status.note(note);
    try {
      port = std::make_unique<SerialPort>(result.port, config.baud);
      gate = FirstLineGate(port->takeWaiting());
      result.bytes += gate.dropped();
      result.droppedAtOpen += gate.dropped();
    } catch (const std::runtime_error& e) {
      // Only a port that is not there yet is worth waiting for; a file that is no tty is not.
      if (!config.reconnect || ::access(result.port.c_str(), F_OK) == 0) throw;
      status.note(std::string(e.what()) + "; waiting for it (--reconnect)");
    }
  } catch (...) {
    // Nothing was received: leave an earlier CSV of the same name alone.
    recorder.discard();
    throw;
  }
  io::StopOnSignal signals;  // Ctrl-C ends the run; the previous handlers come back after
  bool everOpened = port != nullptr;
  const auto start = Clock::now();
  bool haveFirstByte = false;
  Clock::time_point firstByte;
  auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  auto durationOver = [&] {
    return config.duration > 0 && seconds(Clock::now() - start) >= config.duration;
  };
  std::string chunk, typed;
  int commandFd = config.commandFd;
  // Checked telemetry: decided on the first line of each opening and after each reset (a UNO
  // resets when its port opens and comes back plain unless it saved checked lines).
  size_t recordsAtOpen = 0, repliesSeen = 0;
  bool formatDecided = !config.checked, switchedToChecked = false;
  // The board's state ("?"), asked on the first line of each opening and after each reset, so
  // that the recording names the controller it ran (a board that was running when the port
  // opened prints it no more; recorded_controller.hpp).
  size_t recordsAtState = 0;
  bool stateAsked = false;
  // Checked lines only while the board sends them: plain lines and unchecked replies then are
  // rejected and counted, so that noise forming "#boot" or "#fault" counts no reset or fault.
  recorder.trackFormat();
  uint64_t formatLosses = 0;
  const auto sendLine = [&](const std::string& line) {
    std::string why;
    if (!port->write(line + "\n", 500, &why)) {
      status.note("cannot send '" + line + "': " + why);
      return false;
    }
    recorder.noteSent(line, haveFirstByte ? seconds(Clock::now() - firstByte) : 0.0);
    return true;
  };
  // Non-blocking for the run only: a terminal's stdin stays shared with the shell.
  struct Flags {
    int fd, saved;
    ~Flags() {
      if (fd >= 0) ::fcntl(fd, F_SETFL, saved);
    }
  } restore{commandFd, commandFd >= 0 ? ::fcntl(commandFd, F_GETFL) : 0};
  if (commandFd >= 0) ::fcntl(commandFd, F_SETFL, restore.saved | O_NONBLOCK);
  try {
    for (;;) {
      // Commands typed (or piped) while recording: whole lines to the board, each logged.
      // Sent once the board has talked (a whole line since the open): a UNO resets when its
      // port opens and its bootloader listens for a second, and the simulated one starts with
      // its first client, so earlier bytes would meet a UART not yet enabled.
      if (commandFd >= 0 && port && gate.talked()) {
        char buf[256];
        const ssize_t n = ::read(commandFd, buf, sizeof buf);
        if (n == 0) commandFd = -1;  // end of input: go on recording
        if (n > 0) typed.append(buf, size_t(n));
        for (size_t end; (end = typed.find('\n')) != std::string::npos;) {
          std::string line = typed.substr(0, end);
          typed.erase(0, end + 1);
          if (!line.empty() && line.back() == '\r') line.pop_back();
          sendLine(line);
        }
      }
      if (signals.raised()) {
        result.ended = std::string("interrupted by ") + io::StopOnSignal::name();
        break;
      }
      if (durationOver()) {
        result.ended = "duration";
        break;
      }
      // Also after a vanished port: its partial last line may have been the one that counts.
      if (config.maxLines > 0 && recorder.linesReceived() >= config.maxLines) {
        result.ended = "lines";
        break;
      }
      if (!port) {
        // Reconnecting: a UNO unplugged and plugged in comes back under the same name (usually).
        try {
          port = std::make_unique<SerialPort>(result.port, config.baud);
          gate = FirstLineGate(port->takeWaiting());
          result.bytes += gate.dropped();
          result.droppedAtOpen += gate.dropped();
          if (everOpened) ++result.reconnects;
          status.note((everOpened ? "reopened " : "opened ") + result.port);
          everOpened = true;
          recordsAtOpen = recordsAtState = recorder.telemetry().records.size();
          formatDecided = !config.checked;
          stateAsked = false;
          recorder.reopened();
        } catch (const std::exception&) {
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
          continue;
        }
      }
      std::string why;
      const auto state = port->read(chunk, 100, &why);
      if (state == SerialPort::Status::kData) {
        result.bytes += chunk.size();
        const size_t dropped = gate.dropped();
        chunk = gate.pass(chunk);
        result.droppedAtOpen += gate.dropped() - dropped;
        if (chunk.empty()) continue;
        const auto now = Clock::now();
        if (!haveFirstByte) {
          haveFirstByte = true;
          firstByte = now;
        }
        recorder.feed(chunk, seconds(now - firstByte));
        chunk.clear();
        const auto& records = recorder.telemetry().records;
        // A reset brings the board back in its saved format: decided again after its boot line.
        const auto& replies = recorder.telemetry().replies;
        for (; repliesSeen < replies.size(); ++repliesSeen) {
          if (replies[repliesSeen].text.compare(0, 5, "#boot") != 0) continue;
          // Asked at the first record after the boot line, which may have come in this chunk.
          const double bootT = replies[repliesSeen].t;
          stateAsked = false;
          recordsAtState =
              size_t(std::partition_point(records.begin(), records.end(),
                                          [&](const telemetry::Record& r) { return r.t < bootT; }) -
                     records.begin());
          if (config.checked) {
            formatDecided = false;
            recordsAtOpen = records.size();
          }
        }
        // Plain lines for a second where checked ones were due, without a checked boot line
        // (a power cycle's is plain): decided again too.
        if (recorder.telemetry().formatLosses != formatLosses) {
          formatLosses = recorder.telemetry().formatLosses;
          formatDecided = !config.checked;
          recordsAtOpen = records.size();
        }
        if (!formatDecided && records.size() > recordsAtOpen) {
          formatDecided = true;
          if (records.back().sequence < 0 && sendLine("tm checked")) switchedToChecked = true;
        }
        if (!stateAsked && records.size() > recordsAtState) {
          stateAsked = true;  // once: a port that refused it would refuse it again
          sendLine("?");
        }
        status.show(seconds(now - firstByte), recorder);
      } else if (state == SerialPort::Status::kVanished) {
        recorder.endPartialLine();
        port.reset();
        if (!config.reconnect) {
          result.ended = "port closed (" + why + ")";
          break;
        }
        status.note(result.port + " vanished (" + why + "); waiting for it to come back");
      } else {
        status.show(haveFirstByte ? seconds(Clock::now() - firstByte) : 0.0, recorder);
      }
    }
  } catch (...) {
    status.endLine();
    recorder.finish();
    throw;
  }
  if (switchedToChecked && port) sendLine("tm plain");
  status.show(haveFirstByte ? seconds(Clock::now() - firstByte) : 0.0, recorder, true);
  status.endLine();
  result.seconds = seconds(Clock::now() - start);
  recorder.finish();
  return result;
}

}  // namespace board
}  // namespace lazo
