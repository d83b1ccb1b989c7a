#pragma once
/// A pseudo-terminal that carries the simulated UNO's UART both ways, so a serial monitor (or
/// `lazo tune`, `lazo step-test`) can open it like a board's /dev/ttyACM0.
#include <csignal>
#include <cstdint>
#include <string>

namespace lazo {
namespace hil {

class PtyBridge {
 public:
  /// Opens a pty in raw mode; `link` (optional) becomes a symlink to its slave. A link that
  /// exists is replaced only when it is a symlink (a stale one from an earlier run); a regular
  /// file, a directory or a device there is refused. Throws std::runtime_error naming the
  /// problem.
  explicit PtyBridge(const std::string& link = "");
  ~PtyBridge();
  /// Removes the link (if it still points at this pty); the destructor does it too.
  void removeLink();
  PtyBridge(const PtyBridge&) = delete;
  PtyBridge& operator=(const PtyBridge&) = delete;

  const std::string& name() const { return name_; }
  /// Blocks until a client has opened the slave (true), or `seconds` of wall time passed (false;
  /// seconds <= 0: no limit), or *stop became non-zero (false; a signal: Ctrl-C ends the wait).
  /// Afterwards the pty stays usable between clients.
  bool waitForClient(double seconds = 0, const volatile std::sig_atomic_t* stop = nullptr);
  /// Keeps the pty usable between clients from now on, without waiting for one.
  void keepOpen();
  /// Sends one byte to whoever has the slave open; bytes nobody reads are discarded when the
  /// pty's buffer is full (as a UART with nobody listening).
  void write(char c);
  /// The next byte a client wrote into the pty, if any (never blocks).
  bool read(char& c);

 private:
  int master_ = -1;
  int keepOpen_ = -1;  // our own slave descriptor: the pty stays usable between clients
  std::string name_, link_;
  uint64_t written_ = 0;  // bytes queued since the queue was last emptied by us
};

}  // namespace hil
}  // namespace lazo
