#pragma once
/// A pseudo-terminal that carries the simulated UNO's UART, so a serial monitor can open it like
/// a board's /dev/ttyACM0.
#include <cstdint>
#include <string>

namespace lazo {
namespace hil {

class PtyBridge {
 public:
  /// Opens a pty in raw mode; `link` (optional) becomes a symlink to its slave. Throws
  /// std::runtime_error when no pty can be had.
  explicit PtyBridge(const std::string& link = "");
  ~PtyBridge();
  /// Removes the link (if it still points at this pty); the destructor does it too.
  void removeLink();
  PtyBridge(const PtyBridge&) = delete;
  PtyBridge& operator=(const PtyBridge&) = delete;

  const std::string& name() const { return name_; }
  /// Sends one byte to whoever has the slave open; bytes nobody reads are discarded when the
  /// pty's buffer is full (as a UART with nobody listening).
  void write(char c);

 private:
  int master_ = -1;
  int keepOpen_ = -1;  // our own slave descriptor: the pty stays usable between clients
  std::string name_, link_;
  uint64_t written_ = 0;  // bytes queued since the queue was last emptied by us
};

}  // namespace hil
}  // namespace lazo
