#pragma once
/// The disturbance options of every simulation (`lazo sim`, `lazo hil`, `lazo dashboard --sim`,
/// `lazo design`'s prediction), parsed in this one place:
///   --load R@T              a resistor R (Ohm, SI suffix: 100k) across C2 from T s on
///   --input-offset V@T      V (V) added to the plant's input after the PWM from T s on
///   --part NAME=VALUE@T     R1, C1, R2 or C2 becomes VALUE (Ohm or F) at T s
/// each repeatable. Syntax and ranges are checked as the options are parsed (exit 1, one line that
/// names the option, the entry and what is allowed); T against the run's length in resolve().
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/cli/cli_fwd.hpp"
#include "host/plant/disturbances.hpp"

namespace lazo {
namespace sim {

/// The ranges: a load and a part's resistance as --r1's (1 Ohm..100 MOhm), a capacitance as
/// --c1's, an offset of at most the UNO's full scale either way.
constexpr double kMaxInputOffsetVolts = 5;

/// "R@T", "V@T", "NAME=VALUE@T" of the option named (--load, --input-offset, --part); throws
/// std::invalid_argument naming it, the entry and the allowed syntax or range.
plant::Disturbance parseDisturbance(const std::string& option, const std::string& spec);

/// Throws std::invalid_argument when an event lies after the run's end (duration, s) or out of
/// its range (events made in code, not parsed).
void checkDisturbances(const plant::Disturbances& d, double duration);

/// "100 kOhm load across C2 at 20 s; input offset +0.2 V at 30 s" ("" for none): how reports
/// name them.
std::string describe(const plant::Disturbances& d);
/// [{"kind": "load", "t": 20, "value": 1e5, "unit": "Ohm", "description": ...}, ...]; a part
/// change also has "part": "R1".
nlohmann::json toJson(const plant::Disturbances& d);
/// "100 kOhm load at 20 s": a plot's label.
std::string plotLabel(const plant::Disturbance& d);

struct DisturbanceOptions {
  std::vector<std::string> loads, offsets, parts;
  void add(CLI::App& command);
  /// The events in time order (stable: given order within a time); throws
  /// std::invalid_argument for one after the run's end.
  plant::Disturbances resolve(double duration) const;
};

}  // namespace sim
}  // namespace lazo
