#pragma once
/// A pseudo-terminal that carries the simulated UNO's UART both ways, so a serial monitor (or
/// `lazo tune`, `lazo step-test`) can open it like a board's /dev/ttyACM0.
///
/// Like a UART whose port nobody has open, the bridge sends nothing while no client has the pty
/// open, and what a client left unread goes when it closes: the next client reads from the time
/// it opened, not a backlog of old lines. The clients are counted from the open descriptors of
/// the slave in /proc, each time its opens and closes (inotify) say the count may have changed.
#include <csignal>
#include <cstdint>
#include <string>

namespace lazo {
namespace hil {

/// Why a link to the pty may not be made at path, or "": only nothing, a stale link (its target
/// gone) or a link to a pseudo-terminal (an earlier run's) is replaced; a file, or a link to
/// anything else, is somebody's.
std::string ptyLinkProblem(const std::string& path);

class PtyBridge {
 public:
  /// Opens a pty in raw mode; `link` (optional) becomes a symlink to its slave (see
  /// ptyLinkProblem). Throws std::runtime_error naming the problem.
  explicit PtyBridge(const std::string& link = "");
  ~PtyBridge();
  /// Removes the link (if it still points at this pty); the destructor does it too.
  void removeLink();
  PtyBridge(const PtyBridge&) = delete;
  PtyBridge& operator=(const PtyBridge&) = delete;

  const std::string& name() const { return name_; }
  /// Blocks until a client has opened the slave (true), or `seconds` of wall time passed (false;
  /// seconds <= 0: no limit), or *stop became non-zero (false; a signal: Ctrl-C ends the wait).
  bool waitForClient(double seconds = 0, const volatile std::sig_atomic_t* stop = nullptr);
  /// Descriptors of the slave that other processes hold now.
  int clients();
  /// Opens of the slave by other processes so far (inotify: two at once count once): a UNO resets
  /// at each.
  uint64_t opens() {
    clients();
    return opens_;
  }
  /// Sends one byte to the client; with none it is lost (see above). Bytes a client does not
  /// read are discarded, oldest first, when the pty's buffer is full.
  void write(char c);
  /// The next byte a client wrote into the pty, if any (never blocks).
  bool read(char& c);

 private:
  void discardUnread();

  int master_ = -1;
  int own_ = -1;    // our own slave descriptor: reads what nobody else will, counts what waits
  int watch_ = -1;  // inotify on the slave's opens and closes
  int clients_ = 0;
  uint64_t opens_ = 0;
  std::string name_, link_;
  uint64_t written_ = 0;  // bytes queued since the queue was last emptied by us
};

}  // namespace hil
}  // namespace lazo
