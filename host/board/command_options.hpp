#pragma once
/// Options shared by `lazo flash`, `lazo monitor` and `lazo compare`.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "firmware/core/difference_equation.hpp"

namespace lazo {
namespace board {

/// --port and --port-glob (default: board::defaultPortGlobs()).
void addPortOptions(CLI::App& command, std::string& port, std::vector<std::string>& globs);
/// --anti-windup none|clamp-state|conditional into text (default "none").
void addAntiWindupOption(CLI::App& command, std::string& text);
core::AntiWindup antiWindupFrom(const std::string& text);

}  // namespace board
}  // namespace lazo
