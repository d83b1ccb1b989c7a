#pragma once
/// What a port just opened delivers before the board has talked. The bytes waiting when it
/// opened (a USB-serial adapter can hold part of an old line) are not the board answering, nor
/// is the rest of the line they, or the open itself, cut into. A real UNO resets when its port
/// opens and its bootloader listens for about a second before the application prints `#boot`:
/// nothing may be sent to it before it has talked. The first line passed on is the board's
/// `#boot` line or the first whole line after a line end.
#include <cstddef>
#include <string>

namespace lazo {
namespace board {

class FirstLineGate {
 public:
  /// stale: the bytes the port held when it opened (SerialPort::takeWaiting()), dropped.
  explicit FirstLineGate(const std::string& stale = "");
  /// The part of bytes (read after the stale ones, in order) to pass on: nothing up to the end
  /// of a line whose start was not seen, unless that line is a `#boot` line.
  std::string pass(const std::string& bytes);
  /// A whole, non-empty line has passed: the board has talked since the port opened.
  bool talked() const { return talked_; }
  /// Bytes dropped: the stale ones and the rest of the line cut into.
  size_t dropped() const { return dropped_; }

 private:
  enum class State { kUnknownStart, kDropping, kSwallowLf, kPassing };
  State state_;
  std::string held_;  // the first bytes of a line of unknown start while they may be "#boot "
  size_t dropped_ = 0;
  bool talked_ = false, lineHasText_ = false;
};

}  // namespace board
}  // namespace lazo
