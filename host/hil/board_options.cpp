#include "host/hil/board_options.hpp"

#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "host/cli/options.hpp"
#include "host/io/atomic_file.hpp"

namespace lazo {
namespace hil {

void BoardOptions::add(CLI::App& c, bool withPty) {
  c.add_flag("--no-bootloader", noBootloader,
             "Run the application alone, without the UNO's bootloader (Optiboot, from Debian's "
             "arduino-core-avr) in front of it: no 1-s wait after an external reset");
  if (withPty) {
    c.add_flag("--no-reset-on-open", noResetOnOpen,
               "With --pty: the board does not reset when a program opens its port (a UNO's DTR "
               "line resets it)");
  }
  c.add_flag("--no-fast-forward", noFastForward,
             "Execute every cycle: no skipping of the busy-wait passes that change nothing (the "
             "same run to the cycle, slower; for checking that)");
  c.add_option("--eeprom", eepromFile,
               "The board's EEPROM, kept in this file across runs (1024 B; a new file is a "
               "blank board, all 0xFF); written back at the end of the run")
      ->check(cli::outputFile());
}

void BoardOptions::apply(HilConfig& config, bool settingsGiven) const {
  config.bootloader = noBootloader ? "" : defaultBootloaderPath();
  config.fastForward = !noFastForward;
  if (eepromFile.empty()) return;
  if (settingsGiven) {
    throw std::invalid_argument(
        "--eeprom: the file holds the board's saved settings; give either it or settings to "
        "save (--settings, --controller, --gain, ...), not both");
  }
  struct stat st;
  if (::stat(eepromFile.c_str(), &st) != 0) {
    config.eeprom.assign(board::kEepromBytes, 0xFF);  // a new board
    return;
  }
  std::ifstream in(eepromFile, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  if (!S_ISREG(st.st_mode) || (!in.good() && !in.eof())) {
    throw std::invalid_argument("--eeprom: cannot read " + eepromFile);
  }
  if (bytes.size() != board::kEepromBytes) {
    throw std::invalid_argument("--eeprom: " + eepromFile + " holds " +
                                std::to_string(bytes.size()) +
                                " bytes, not an EEPROM image of 1024 (an earlier run's --eeprom "
                                "file, or a new name for a blank board)");
  }
  config.eeprom = std::move(bytes);
}

void BoardOptions::save(const std::vector<uint8_t>& eeprom) const {
  if (eepromFile.empty() || eeprom.empty()) return;
  io::writeFileAtomically(eepromFile, std::string(eeprom.begin(), eeprom.end()));
}

std::string BoardOptions::describe() const {
  return noBootloader ? "no bootloader" : "the UNO's bootloader (Optiboot)";
}

}  // namespace hil
}  // namespace lazo
