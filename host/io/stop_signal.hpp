#pragma once
/// SIGINT, SIGTERM and SIGHUP (a closed terminal or ssh session) turned into a flag while a run
/// records: the run ends at its next check and writes what it has (marked partial), removing its
/// links and temporaries, instead of dying with its outputs unwritten.
#include <csignal>

#include <array>

namespace lazo {
namespace io {

/// The signals that end a run as Ctrl-C does (StopOnSignal, board::InterruptibleWaits).
constexpr std::array<int, 3> kStopSignals = {SIGINT, SIGTERM, SIGHUP};

class StopOnSignal {
 public:
  /// Installs the handlers (the previous ones come back in the destructor).
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  /// Non-zero once a signal arrived: the signal's number.
  static const volatile std::sig_atomic_t* flag();
  static int received() { return *flag(); }
  /// "SIGINT", "SIGTERM", "SIGHUP" or "" when none arrived.
  static const char* name();
  bool raised() const { return received() != 0; }

 private:
  struct sigaction previous_[kStopSignals.size()];
};

}  // namespace io
}  // namespace lazo
