#pragma once
/// `lazo tune`: settings onto a running board over the bench link, with no rebuild: from flags
/// or from the controller record of `lazo design --json`, each command acknowledged, then the
/// board's state read back and compared with what was sent, and optionally saved to EEPROM.
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/controller_record.hpp"
#include "host/board/bench_link.hpp"

namespace lazo {
namespace board {

struct TuneRequest {
  std::string settingsFile;    ///< a record, or `lazo design --json` output; empty: none
  std::optional<double> gain;  ///< PI K, V/V
  std::optional<double> zero;  ///< PI z0
  std::optional<core::AntiWindup> antiWindup;
  std::optional<core::ControllerKind> controller;
  std::optional<double> halfPeriod;  ///< s, the square wave's (`half S`)
  bool save = false;
};

struct TuneStep {
  std::string sent, reply;
};

struct TuneResult {
  std::vector<TuneStep> steps;
  BoardState before, after;
  /// What the board must report: the PI as the `k` command rounds it, the policy, the law, the
  /// state feedback's constants CRC.
  std::string gain, zero, antiWindup, controller, stateFeedbackCrc;
  std::string halfPeriod;  ///< s, as the board prints it ("6.0")
  std::string saveReply;   ///< "#ok save slot=1 seq=3" with save
  /// The PI of the settings file as the board holds it differs by a Q15 count from the file's
  /// (the `k` command carries 4 + 5 decimals): said here, empty otherwise.
  std::string note;
  /// What a settings file left as the board had it, because the record names the other law
  /// ("the board's PI (K = 2.2000, ...): sf.json names the state feedback"); else empty.
  std::string left;
};

/// The commands for request over the board's state `before` (the `k` line's K keeps 4
/// decimals, z0 5). Throws std::invalid_argument naming a value the board's fixed point cannot
/// hold, or a request that changes nothing.
std::vector<std::string> tuneCommands(const TuneRequest& request, const BoardState& before,
                                      TuneResult& expected);

/// What `lazo tune` without --save says, once it succeeded, about what undoes its settings (the
/// firmware keeps the live settings in RAM over an external or watchdog reset, checked by a CRC;
/// a power-on starts from the EEPROM's).
inline constexpr const char* kUnsavedTuneNote =
    "not saved: the board keeps these settings over a reset (as when a program opens its port) "
    "but a power cycle starts it from the settings saved in its EEPROM; --save keeps them";

/// Reads the state, sends the commands, reads the state again and checks it; saves on request.
/// Throws std::runtime_error with one line when the board refuses, does not answer, or reports
/// something other than what was sent.
TuneResult runTune(BenchLink& link, const TuneRequest& request);

/// A number the board reported in its state (`#TAG KEY=VALUE`), or std::runtime_error naming
/// the field and what it said ("the board's #pi line says k=abc, not a number"): its replies
/// are checked where they are read, never left to std::stod (whose error says only "stod").
/// integer: a whole number in 0..65535 (a CRC) is required.
double boardNumber(const BoardState& state, const std::string& tag, const std::string& key,
                   bool integer = false);

/// The board's report of a PI with these command values: "K" to 4 decimals and "z0" to 5, as the
/// firmware prints them (`#pi k=... z=...`).
void reportedPi(int32_t gainTimes1e4, int32_t zeroTimes1e5, std::string& gain, std::string& zero);

}  // namespace board
}  // namespace lazo
