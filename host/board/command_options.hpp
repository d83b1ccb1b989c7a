#pragma once
/// Options shared by the commands that open the board's port (flash, monitor, tune, step-test,
/// dashboard).
#include <string>
#include <vector>

#include "host/cli/cli_fwd.hpp"

namespace lazo {
namespace board {

/// --port and --port-glob (default: board::defaultPortGlobs()).
void addPortOptions(CLI::App& command, std::string& port, std::vector<std::string>& globs);
/// --baud, one of the rates SerialPort opens at (its default: baud as given).
void addBaudOption(CLI::App& command, int& baud, const std::string& description);

}  // namespace board
}  // namespace lazo
