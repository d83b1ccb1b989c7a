#pragma once
/// A serial port of the host (a UNO's /dev/ttyACM0, a USB adapter's /dev/ttyUSB0, or the pty of
/// `lazo hil --pty`) in raw mode, read without blocking, with errors a bench user can act on.
#include <string>
#include <vector>

namespace lazo {
namespace board {

/// Where a board usually appears on Linux; the default of `--port-glob`.
inline const std::vector<std::string>& defaultPortGlobs() {
  static const std::vector<std::string> kGlobs{"/dev/ttyACM*", "/dev/ttyUSB*"};
  return kGlobs;
}

/// The ports matching the patterns, sorted, each pattern's matches in turn.
std::vector<std::string> findPorts(const std::vector<std::string>& globs = defaultPortGlobs());

/// The port to use when the user named none: the first of findPorts(globs). Throws
/// std::runtime_error saying where it looked and what to try when there is none; when there are
/// several, `note` (if given) receives a one-line remark naming the others.
std::string choosePort(const std::vector<std::string>& globs, std::string* note = nullptr);

/// Checks that path is a serial port nobody else holds: exists, is a tty, can be opened and
/// locked. Throws std::runtime_error with one line saying what is wrong and what to try.
void checkPortUsable(const std::string& path);

/// For the commands that wait for a port to appear: throws std::runtime_error when path exists
/// but can never be a serial port (a regular file, a folder, /dev/null), without opening it
/// (opening a UNO's port resets the board).
void requireSerialPortIfPresent(const std::string& path);

/// The rates SerialPort opens at, "9600, 19200, 38400, 57600, 115200".
std::string supportedBauds();
/// "" when SerialPort opens at baud, else why not: "baud rate B is not one of " supportedBauds().
std::string unsupportedBaud(int baud);

class SerialPort {
 public:
  /// Opens path at baud (8N1, raw, no flow control, non-blocking) and takes an exclusive lock
  /// (flock and TIOCEXCL), so a second monitor or avrdude gets "busy" instead of half the bytes.
  /// Throws std::runtime_error as checkPortUsable. Input already queued is kept, not flushed:
  /// takeWaiting() hands it to a FirstLineGate (host/board/first_line.hpp).
  SerialPort(const std::string& path, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  enum class Status {
    kData,         ///< bytes appended
    kTimeout,      ///< nothing within the timeout
    kInterrupted,  ///< a signal arrived (e.g. SIGINT)
    kVanished,     ///< the device went away: EIO, ENXIO, hang-up, end of file
  };
  /// Waits up to timeoutMs (ms) for input and appends what there is to out. On kVanished, why
  /// says what happened ("hang-up", "Input/output error", ...).
  Status read(std::string& out, int timeoutMs, std::string* why = nullptr);
  /// Writes all of bytes (a command line), waiting up to timeoutMs (ms) for room; false when the
  /// port refused them or stayed full, with why saying what happened.
  bool write(const std::string& bytes, int timeoutMs = 500, std::string* why = nullptr);
  /// The bytes there are now, without waiting (right after the open: those the port held when
  /// it opened). A port that went away gives what it had; the next read() says so.
  std::string takeWaiting();

  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace board
}  // namespace lazo
