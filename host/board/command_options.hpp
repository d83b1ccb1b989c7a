#pragma once
/// Options shared by `lazo flash`, `lazo monitor` and `lazo compare`.
#include <string>
#include <vector>

#include "host/cli/cli_fwd.hpp"

namespace lazo {
namespace board {

/// --port and --port-glob (default: board::defaultPortGlobs()).
void addPortOptions(CLI::App& command, std::string& port, std::vector<std::string>& globs);

}  // namespace board
}  // namespace lazo
