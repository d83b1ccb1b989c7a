#pragma once
/// The board behind `lazo dashboard`: the simulated UNO (the real .hex in simavr, paced to wall
/// time) or a serial port (a UNO, a USB adapter, a pty). Each runs in its own thread until stop
/// is set, feeding the session what the board sends and sending it the session's commands; a
/// lost board is reconnected (the simulator restarted, the port reopened) while the session
/// keeps recording.
#include <atomic>
#include <string>
#include <vector>

#include "firmware/core/board.hpp"
#include "host/dashboard/session.hpp"
#include "host/hil/board_options.hpp"
#include "host/sim/scenario.hpp"

namespace lazo {
namespace dashboard {

struct SimLinkConfig {
  sim::Scenario scenario;
  std::string firmware;       ///< .hex or .elf; empty: this build's lazo.hex
  double pace = 1;            ///< simulated seconds per wall second, > 0
  double restartPause = 1.0;  ///< wall s between the end of a run and the next
  hil::BoardOptions board;    ///< the bootloader, the EEPROM's file (written after each run)
};

/// Runs the scenario in simavr again and again until stop; bytes from the board arrive through
/// HilConfig::onUartByte, bytes to it leave through HilConfig::pollInput. Session time is the
/// simulated time, the runs one after the other. A run that ended starts the next one with its
/// EEPROM (what was saved from the page survives the restart, as on a board that was
/// unplugged); the live settings start from there, as after a power-on.
void runSimLink(Session& session, const SimLinkConfig& config, const std::atomic<bool>& stop);

struct PortLinkConfig {
  std::string port;
  int baud = int(board::kUartBaud);
  double retry = 0.5;  ///< wall s between attempts to open the port
};

/// Opens the port (retrying while it cannot be opened), reads it, writes the commands; reopens
/// it when it vanishes, until stop. Session time is host time since the session began.
void runPortLink(Session& session, const PortLinkConfig& config, const std::atomic<bool>& stop);

}  // namespace dashboard
}  // namespace lazo
