#pragma once
/// SIGINT and SIGTERM turned into a flag while a run records: the run ends at its next check and
/// writes what it has (marked partial) instead of dying with its outputs unwritten.
#include <csignal>

namespace lazo {
namespace io {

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
  /// "SIGINT", "SIGTERM" or "" when none arrived.
  static const char* name();
  bool raised() const { return received() != 0; }

 private:
  struct sigaction previousInt_, previousTerm_;
};

}  // namespace io
}  // namespace lazo
