#pragma once
/// The controller a recording ran, as the board said it (its state lines, the answer to `?`, and
/// its acknowledgements): what `lazo monitor`, `lazo step-test` and `lazo dashboard --port` write
/// into their CSV's header comment and their JSON, and what `lazo compare` simulates when it is
/// given no controller. One form, written and read here:
///   # controller t=0.512 ctl=state-feedback k=1.5995 z=0.95943 aw=none sf_crc=26861
/// (t: the recording's time of the line that completed it; one comment for each change).
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/controller_record.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace board {

struct RecordedController {
  double t = 0;                    ///< from this reply on, s (the recording's clock)
  std::string law;                 ///< ctl= of #loop: "pi" or "state-feedback"
  std::string gain, zero, policy;  ///< k=, z=, aw= of #pi, as the board printed them
  std::string stateFeedbackCrc;    ///< crc= of #sf: the CRC-16 of its 14 constants
  /// "ctl=state-feedback k=1.5995 z=0.95943 aw=none sf_crc=26861"
  std::string text() const;
  bool operator==(const RecordedController& o) const { return text() == o.text(); }
};

/// The controllers the replies name, in order: one each time the law, the PI or the state
/// feedback's CRC changed, once all three are known since the start or the last `#boot` (a reset
/// may come back with other settings: a power cycle loads the EEPROM's).
std::vector<RecordedController> recordedControllers(
    const std::vector<telemetry::LineAssembler::Line>& replies);

/// The CSV header comments ("controller t=... ..." without the '#') of each.
std::vector<std::string> controllerComments(const std::vector<RecordedController>& controllers);
/// Back from a CSV's comments (others are skipped). Throws std::invalid_argument naming path and
/// the field when a controller comment does not read.
std::vector<RecordedController> controllersFromComments(const std::vector<std::string>& comments,
                                                        const std::string& path);

/// [{"t", "law", "gain", "zero", "anti_windup", "state_feedback_crc"}, ...] (numbers as numbers).
nlohmann::json controllersToJson(const std::vector<RecordedController>& controllers);

/// The settings that run c: image's, with c's law and the PI the board printed (its `k` command's
/// rounding: the same Q15 coefficients); a state feedback must be the image's own constants
/// (the board reports only their CRC). Throws std::invalid_argument saying what to give instead.
core::Settings settingsOf(const RecordedController& c, const core::Settings& image);

/// What `lazo compare` simulates for a log given no controller: the first the log's comments
/// name (settingsOf), with a note saying so, and when the board changed it later; nothing when
/// they name none. Throws as controllersFromComments and settingsOf.
std::optional<core::Settings> recordedSettings(const std::vector<std::string>& comments,
                                               const std::string& path, const core::Settings& image,
                                               std::string& note);

}  // namespace board
}  // namespace lazo
