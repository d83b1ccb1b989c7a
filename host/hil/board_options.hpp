#pragma once
/// The simulated UNO's own options, shared by `lazo hil` and `lazo dashboard --sim`: the
/// bootloader in front of the application, the reset when a program opens the port, and an
/// EEPROM that lives in a file across runs ("save, power off, power on" rehearsed).
#include <string>
#include <vector>

#include "host/cli/cli_fwd.hpp"
#include "host/hil/simavr_board.hpp"

namespace lazo {
namespace hil {

struct BoardOptions {
  bool noBootloader = false;
  bool noResetOnOpen = false;
  bool noFastForward = false;
  std::string eepromFile;
  /// withPty: also --no-reset-on-open (the port's DTR reset exists with --pty only).
  void add(CLI::App& command, bool withPty = true);
  /// Puts the bootloader and the EEPROM (the file's, or blank when it does not exist yet) into
  /// config; throws std::invalid_argument for a file that is not a 1 KB EEPROM image, or one given
  /// with settings to save (both would write the EEPROM).
  void apply(HilConfig& config, bool settingsGiven) const;
  /// Writes the EEPROM at the end of a run into the file (atomically), if one was given.
  void save(const std::vector<uint8_t>& eeprom) const;
  /// "the UNO's bootloader (Optiboot)" or "no bootloader", for reports.
  std::string describe() const;
};

}  // namespace hil
}  // namespace lazo
