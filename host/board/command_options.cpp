#include "host/board/command_options.hpp"

#include "host/board/serial_port.hpp"

namespace lazo {
namespace board {

void addPortOptions(CLI::App& c, std::string& port, std::vector<std::string>& globs) {
  c.add_option("--port,-p", port,
               "Serial port of the board (default: the first match of --port-glob)");
  globs = defaultPortGlobs();
  c.add_option("--port-glob", globs, "Where to look for the board when --port is not given")
      ->capture_default_str();
}

void addAntiWindupOption(CLI::App& c, std::string& text) {
  c.add_option("--anti-windup", text,
               "The firmware's PI state policy: none (seed firmware), clamp-state, conditional")
      ->check(CLI::IsMember({"none", "clamp-state", "conditional"}))
      ->capture_default_str();
}

core::AntiWindup antiWindupFrom(const std::string& text) {
  if (text == "clamp-state") return core::AntiWindup::kClampState;
  if (text == "conditional") return core::AntiWindup::kConditional;
  return core::AntiWindup::kNone;
}

}  // namespace board
}  // namespace lazo
