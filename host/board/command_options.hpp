#pragma once
/// Options shared by the commands that open the board's port (flash, monitor, tune, step-test,
/// dashboard).
#include <signal.h>

#include <string>
#include <vector>

#include "host/cli/cli_fwd.hpp"
#include "host/io/stop_signal.hpp"

namespace lazo {
namespace board {

/// --port and --port-glob (default: board::defaultPortGlobs()).
void addPortOptions(CLI::App& command, std::string& port, std::vector<std::string>& globs);
/// --baud, one of the rates SerialPort opens at (its default: baud as given).
void addBaudOption(CLI::App& command, int& baud, const std::string& description);

/// While it lives, Ctrl-C (SIGINT, SIGTERM, SIGHUP: io::kStopSignals) interrupts the port's waits
/// instead of ending the process (the bench link then throws "interrupted"), so that a command that
/// opened the loop puts the board back before it ends.
class InterruptibleWaits {
 public:
  InterruptibleWaits();
  ~InterruptibleWaits();
  InterruptibleWaits(const InterruptibleWaits&) = delete;
  InterruptibleWaits& operator=(const InterruptibleWaits&) = delete;

 private:
  struct sigaction old_[io::kStopSignals.size()] = {};
};

}  // namespace board
}  // namespace lazo
