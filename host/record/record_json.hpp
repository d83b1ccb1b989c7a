#pragma once
/// The controller record (firmware/core/controller_record.hpp) as the host shows and stores it:
/// JSON (the `record` of `lazo design --json`, what `--settings FILE` reads and `lazo tune`
/// sends), a one-line description for every report, and the EEPROM bytes of a saved record.
///
/// JSON form (format "lazo-settings", version = core::kRecordFormat):
///   {"format": "lazo-settings", "version": 2, "controller": "pi", "ts": 0.1,
///    "anti_windup": "none", "u_min": 0.0, "u_max": 5.0,
///    "pi": {"gain": 1.5996, "zero": 0.9594, "g0": 1.5996, "g1": -1.53465,
///           "g0_q15": 13065, "g1_q15": -12535},
///    "reference": "switch", "fixed_reference": 2.5, "telemetry": "plain"}
/// Reading needs "controller" and that law's constants ("pi" or "state_feedback"); the PI's are
/// "gain" and "zero" (or "g0" and "g1"), and "g0_q15"/"g1_q15", when present, must be what they
/// give. Everything else is optional and keeps its value from the base settings.
#include <array>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "firmware/core/controller_record.hpp"
#include "firmware/core/names.hpp"
#include "firmware/core/settings_store.hpp"

namespace lazo {
namespace record {

/// The PI's K (V/V) and zero z0 of a record, from its fixed-point coefficients.
double gainOf(const core::ControllerRecord& r);
double zeroOf(const core::ControllerRecord& r);

/// A record with the PI C(z) = K (z - z0)/(z - 1). Throws std::invalid_argument naming the
/// value that does not fit (|K| and |K z0| below 4.01 V/V, both finite).
core::ControllerRecord piRecord(double gain, double zero,
                                core::AntiWindup policy = core::AntiWindup::kNone);

/// The one check of what the firmware can run, for every controller kind, used by `lazo design`
/// (the PI and the state feedback), the header writers and the settings reader: a record made
/// for the sample period ts (s). "" when it can run it, else why, one message for each refusal
/// ("Ts = 0.2 s is not the firmware's 0.1 s (it samples every 100 ms): redesign with --ts 0.1").
std::string whyFirmwareCannotRun(const core::ControllerRecord& r, double ts);
/// Its first check alone, for a design that has no record yet.
std::string whyFirmwareCannotSample(double ts);

nlohmann::json toJson(const core::Settings& s);
/// Settings from JSON over base; throws std::invalid_argument naming the member that is wrong.
core::Settings settingsFromJson(const nlohmann::json& j, const core::Settings& base);
/// Reads a settings file: a JSON object that is a record, or has one in its "record" member (the
/// output of `lazo design --json`). Throws naming the file.
core::Settings readSettingsFile(const std::string& path, const core::Settings& base);
/// What a settings file that is a design (`lazo design --json`) says of itself beyond its
/// record: "" or "its design does not meet its specs (the first conflict)". Throws as
/// readSettingsFile.
std::string designCaveat(const std::string& path);

/// The state feedback's constants in volts (V/V): what the design computes and JSON shows.
struct StateFeedbackValues {
  double aMinusI[4] = {};  ///< A - I of the ZOH plant, row-major
  double b[2] = {};
  double m[3] = {};  ///< correction gains of v1, v2, d
  double p[3] = {};  ///< P = p . z^-
  double kr = 0;     ///< reference gain Nu + K Nx
  double gy = 0;     ///< output gain Kaug M
};
/// To the firmware's fixed point (firmware/core/state_feedback.hpp). Throws std::invalid_argument
/// naming the constant that does not fit its format.
core::StateFeedbackConstants toFixedPoint(const StateFeedbackValues& v);
StateFeedbackValues fromFixedPoint(const core::StateFeedbackConstants& c);

/// "PI K = 1.5995, z0 = 0.95943 (Q15 13065, -12535), anti-windup none" (the image's K 1.5996)
std::string describe(const core::ControllerRecord& r);
/// True for the seed's controller: the PI K = 1.5996, z0 = 0.9594, u(k-1) stored unclamped
/// (001, eq. 36 and Listing 1), 0..5 V.
bool isSeedController(const core::ControllerRecord& r);

/// The EEPROM of a board that saved s once (slot 0, sequence 1); the rest erased.
std::array<uint8_t, 1024> eepromWith(const core::Settings& s);

/// A table's names in its enum's order (firmware/core/names.hpp).
std::vector<std::string> namesOf(core::NameTable table);
/// Enum names, one table (the firmware's): "none" <-> AntiWindup::kNone, ...
std::string antiWindupName(core::AntiWindup a);
core::AntiWindup antiWindupFromName(const std::string& name);  ///< throws std::invalid_argument
std::vector<std::string> antiWindupNames();
std::string referenceSourceName(core::ReferenceSource s);
std::string telemetryFormatName(core::TelemetryFormat f);
std::string controllerKindName(core::ControllerKind k);

}  // namespace record
}  // namespace lazo
