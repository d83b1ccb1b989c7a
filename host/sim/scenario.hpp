#pragma once
/// A run of the seed's experiment, shared by `lazo sim` (host-native) and `lazo hil` (simavr):
/// plant, initial state, duration, potentiometer and switch profiles, and the controller: the
/// record the image carries and the settings saved in the board's EEPROM, if any (what the
/// board loads at start), with bytes sent to the board and resets during the run.
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "firmware/core/board.hpp"
#include "firmware/core/controller_record.hpp"
#include "host/cli/cli_fwd.hpp"
#include "host/cli/options.hpp"
#include "host/plant/disturbances.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/sim/disturbance_options.hpp"

namespace lazo {
namespace sim {

using cli::kMaxDurationS;
using cli::kMaxFarad;
using cli::kMaxOhm;
using cli::kMinFarad;
using cli::kMinOhm;

/// Piecewise-constant signal: the value of the last point at or before t (the first before it).
struct Profile {
  std::vector<std::pair<double, double>> points;  ///< (t in s, value), t increasing
  double at(double t) const;
  /// "t:v,t:v,..." (e.g. "0:2.0,10:3.0"); one bare value "v" means constant. Throws
  /// std::invalid_argument naming the option, the bad entry and the allowed range.
  static Profile parse(const std::string& text, const std::string& option, double lo, double hi);
};

/// Bytes sent to the board's UART at a simulated time (commands of the bench link).
struct TimedBytes {
  double t = 0;  ///< s from the first sample
  std::string bytes;
};

/// A2 failing during a run: open (the input floats high and reads full scale), short (0 V), or
/// stuck (the last value converted before it began, held).
struct SensorFault {
  enum class Kind { kOpen, kShort, kStuck };
  Kind kind = Kind::kOpen;
  double t = 0;         ///< s from the first sample
  double duration = 0;  ///< s; 0: to the end of the run
  bool activeAt(double time) const { return time >= t && (duration == 0 || time < t + duration); }
  /// "T:open|short|stuck[:DURATION]"; throws std::invalid_argument naming --a2-fault.
  static SensorFault parse(const std::string& spec);
};

/// How the circuit is wired: as the lab draws it, or one of the mistakes of a first hour on the
/// breadboard, each simulated as that circuit really behaves.
enum class Wiring {
  kCorrect,
  kA2Open,          ///< A2 on nothing: a floating input reads what its sample-and-hold kept
  kA2OnC1,          ///< A2 on the R1/C1 node instead of C2's
  kC2Missing,       ///< no C2: A2 reads C1's node through R2 (no current flows)
  kC1Missing,       ///< no C1: R1 + R2 charge C2, one time constant
  kSwitchFloating,  ///< pin 7 on nothing: it reads whatever it picks up
  kPwmUnconnected,  ///< pin 6 does not reach R1: the circuit sees 0 V
};
/// The names of --wiring, in Wiring order ("correct", "a2-open", ...).
const std::vector<std::string>& wiringNames();

struct Scenario {
  double duration = 48;  ///< s: four periods of the 12-s square wave (seed Fig. 11)
  plant::RcLadder plant;
  std::string plantSource;              ///< "" for components; else what stands for --plant's model
  double v1Initial = 0, v2Initial = 0;  ///< V on C1 and C2 at t = 0
  Profile potentiometer{{{0.0, 0.0}}};  ///< V on A1
  Profile switchHigh{{{0.0, 0.0}}};     ///< 1: HIGH (potentiometer), 0: LOW
  /// The image's own record (its descriptor): `lazo hil` reads it from the .hex it runs.
  core::Settings image = core::defaultSettings();
  /// Settings in the board's EEPROM at start, as if tuned and saved; empty: a blank EEPROM.
  std::optional<core::Settings> saved;
  std::vector<TimedBytes> sends;             ///< in time order
  std::vector<double> resets;                ///< s: external resets (the reset pin), in time order
  std::vector<double> powerCycles;           ///< s: power off and on (RAM lost), in time order
  double supplyVolts = board::kSupplyVolts;  ///< AVcc: the PWM's high level, the ADC's reference
  Wiring wiring = Wiring::kCorrect;
  double adcNoiseLsb = 0;                 ///< rms Gaussian noise on A2, in ADC steps (5 V / 1024)
  uint64_t noiseSeed = 1;                 ///< of that noise: the same sequence in every run
  std::vector<SensorFault> sensorFaults;  ///< in time order
  plant::Disturbances disturbances;       ///< loads, input offsets, part changes during the run

  /// What the board runs at start: the saved settings, else the image's.
  const core::Settings& settings() const { return saved ? *saved : image; }
  uint32_t samples() const;  ///< 100-ms samples in the run
  /// The circuit as wired over the run, with the disturbances (what both boards integrate): the
  /// ladder's model, x = [v1, v2], y what A2 is connected to.
  plant::PlantSchedule circuitSchedule() const;
  /// Pin 7's level at t: the switch profile, or what a floating pin picks up.
  std::function<bool(double)> switchLevel() const;
  /// Throws std::invalid_argument naming what is out of range.
  void validate() const;
};

/// The controller options of `lazo sim`, `lazo hil` and `lazo compare`: --settings FILE,
/// --controller, --anti-windup, --gain/--zero, --half-period, applied over the image's record in
/// that order. Given any, the run starts with the result saved in the board's EEPROM (as if tuned
/// and saved).
struct ControllerOptions {
  std::string controllerText, antiWindupText, settingsFile;
  double gain = 0, zero = 0, halfPeriod = 6;
  CLI::Option* gainOption = nullptr;
  CLI::Option* zeroOption = nullptr;
  CLI::Option* halfPeriodOption = nullptr;
  void add(CLI::App& command);
  /// The settings to save, or nothing when no option was given; throws std::invalid_argument.
  std::optional<core::Settings> resolve(const core::Settings& image) const;
};

/// The simulated circuit's options, shared by `lazo sim`, `lazo hil`, `lazo dashboard --sim` and
/// `lazo compare`: --r1 --r2 --c1 --c2, or --plant FILE (a model JSON, simulated as the RC ladder
/// with its poles, plant::equivalentLadder).
struct LadderOptions {
  std::string file;
  CLI::Option* components[4] = {nullptr, nullptr, nullptr, nullptr};
  void add(CLI::App& command, plant::RcLadder& ladder);
  /// Replaces ladder by --plant's, if given; returns what stands for its model ("" for the
  /// components). Throws std::invalid_argument for both at once or a model no ladder holds.
  std::string resolve(plant::RcLadder& ladder) const;
};

/// Options shared by `lazo sim` and `lazo hil`; call resolve() in the callback.
struct ScenarioOptions {
  Scenario scenario;
  CLI::Option* durationOption = nullptr;  ///< unset: 8 half periods of the square wave
  ControllerOptions controller;
  std::string potentiometerText, switchText;
  std::vector<std::string> sendTexts;
  std::vector<std::string> faultTexts;
  std::string wiringText;
  LadderOptions ladder;
  DisturbanceOptions disturbances;
  void add(CLI::App& command);
  /// Parses the texts and validates, over the image's record; throws std::invalid_argument.
  Scenario resolve(const core::Settings& image = core::defaultSettings()) const;
};

/// A2 as the ADC sees it in a run of the scenario: the plant output with the scenario's noise,
/// then its sensor faults (a fault replaces what noise would add), as a function of the plant
/// output (V) and t (s). Both boards call it once per A2 conversion, in order, so they see the same
/// noise. Empty when there is nothing to add.
std::function<double(double, double)> sensorModel(const Scenario& scenario);

/// "T:TEXT" of --send and --inject-garbage, TEXT with C escapes (\n \r \t \\ \xNN); `option`
/// names the option in messages. Throws std::invalid_argument.
TimedBytes parseTimedBytes(const std::string& spec, const std::string& option);

}  // namespace sim
}  // namespace lazo
