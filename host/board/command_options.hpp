#pragma once
/// Options shared by the commands that open the board's port (flash, monitor, tune, step-test,
/// dashboard).
#include <signal.h>

#include <string>
#include <vector>

#include "host/cli/cli_fwd.hpp"

namespace lazo {
namespace board {

/// --port and --port-glob (default: board::defaultPortGlobs()).
void addPortOptions(CLI::App& command, std::string& port, std::vector<std::string>& globs);
/// --baud, one of the rates SerialPort opens at (its default: baud as given).
void addBaudOption(CLI::App& command, int& baud, const std::string& description);

/// While it lives, Ctrl-C (SIGINT, SIGTERM) interrupts the port's waits instead of ending the
/// process (the bench link then throws "interrupted"), so that a command that opened the loop
/// puts the board back before it ends.
class InterruptibleWaits {
 public:
  InterruptibleWaits();
  ~InterruptibleWaits();
  InterruptibleWaits(const InterruptibleWaits&) = delete;
  InterruptibleWaits& operator=(const InterruptibleWaits&) = delete;

 private:
  struct sigaction oldInt_ {
  }, oldTerm_{};
};

}  // namespace board
}  // namespace lazo
