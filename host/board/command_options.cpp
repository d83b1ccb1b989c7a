#include "host/board/command_options.hpp"

#include <CLI/CLI.hpp>

#include "host/board/serial_port.hpp"
#include "host/cli/options.hpp"
#include "host/io/stop_signal.hpp"

namespace lazo {
namespace board {

void addPortOptions(CLI::App& c, std::string& port, std::vector<std::string>& globs) {
  c.add_option("--port,-p", port,
               "Serial port of the board (default: the first match of --port-glob)")
      ->check(cli::nonEmpty());
  globs = defaultPortGlobs();
  c.add_option("--port-glob", globs, "Where to look for the board when --port is not given")
      ->capture_default_str();
}

namespace {
extern "C" void onInterruptibleSignal(int) {}
}  // namespace

InterruptibleWaits::InterruptibleWaits() {
  struct sigaction action {};
  action.sa_handler = onInterruptibleSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: poll() returns EINTR
  for (size_t i = 0; i < io::kStopSignals.size(); ++i) {
    sigaction(io::kStopSignals[i], &action, &old_[i]);
  }
}

InterruptibleWaits::~InterruptibleWaits() {
  for (size_t i = 0; i < io::kStopSignals.size(); ++i) {
    sigaction(io::kStopSignals[i], &old_[i], nullptr);
  }
}

void addBaudOption(CLI::App& c, int& baud, const std::string& description) {
  const CLI::Validator rate(
      [](std::string& text) {
        // A rate of digits first: std::stoi then takes it whole.
        if (!cli::integer(0, 10000000)(text).empty()) {
          return "'" + text + "' is not one of " + supportedBauds();
        }
        return unsupportedBaud(std::stoi(text));
      },
      "one of " + supportedBauds());
  c.add_option("--baud", baud, description)->check(rate)->capture_default_str();
}

}  // namespace board
}  // namespace lazo
