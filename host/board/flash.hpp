#pragma once
/// `lazo flash`: the firmware .hex onto a UNO through its bootloader with avrdude
/// (-p m328p -c arduino -b 115200), with the port found and checked first and avrdude's failures
/// turned into one line saying what to try.
#include <string>
#include <vector>

namespace lazo {
namespace board {

struct FlashConfig {
  std::string hex;                        ///< the image; must exist unless buildCommand makes it
  std::vector<std::string> buildCommand;  ///< run first when not empty (cmake --build ...)
  std::string port;                       ///< empty: the first of portGlobs
  std::vector<std::string> portGlobs;
  std::string avrdude = "avrdude";  ///< program name (looked up on PATH) or path
  int baud = 115200;                ///< the UNO's optiboot
  bool dryRun = false;              ///< print the commands, run nothing
  bool verbose = false;             ///< pass avrdude's output through
};

/// The avrdude argument vector (argv[0] is config.avrdude) for port.
std::vector<std::string> avrdudeCommand(const FlashConfig& config, const std::string& port);

/// One shell-quoted line of a command, for --dry-run and messages.
std::string shellLine(const std::vector<std::string>& argv);

/// avrdude's output and exit status as one line naming the likely cause and what to try.
std::string diagnoseAvrdude(const std::string& output, int exitStatus, const std::string& port);

/// Builds (if asked), checks the image and the port, runs avrdude. Prints the commands (dry run)
/// or a one-line result on stdout; throws std::runtime_error with one line on any failure.
void flash(const FlashConfig& config);

}  // namespace board
}  // namespace lazo
