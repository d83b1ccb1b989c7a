#pragma once
/// A run of the seed's experiment, shared by `lazo sim` (host-native) and `lazo hil` (simavr):
/// plant, initial state, duration, potentiometer and switch profiles, anti-windup policy.
#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

#include "firmware/core/difference_equation.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace sim {

/// Piecewise-constant signal: the value of the last point at or before t (the first before it).
struct Profile {
  std::vector<std::pair<double, double>> points;  ///< (t in s, value), t increasing
  double at(double t) const;
  /// "t:v,t:v,..." (e.g. "0:2.0,10:3.0"); one bare value "v" means constant. Throws
  /// std::invalid_argument naming the option, the bad entry and the allowed range.
  static Profile parse(const std::string& text, const std::string& option, double lo, double hi);
};

struct Scenario {
  double duration = 48;  ///< s: four periods of the 12-s square wave (seed Fig. 11)
  plant::RcLadder plant;
  double v1Initial = 0, v2Initial = 0;  ///< V on C1 and C2 at t = 0
  Profile potentiometer{{{0.0, 0.0}}};  ///< V on A1
  Profile switchHigh{{{0.0, 0.0}}};     ///< 1: HIGH (potentiometer), 0: LOW
  core::AntiWindup antiWindup = core::AntiWindup::kNone;

  uint32_t samples() const;  ///< 100-ms samples in the run
  /// Throws std::invalid_argument naming what is out of range.
  void validate() const;
};

const char* antiWindupName(core::AntiWindup mode);

/// Options shared by `lazo sim` and `lazo hil`; call resolve() in the callback.
struct ScenarioOptions {
  Scenario scenario;
  std::string potentiometerText, switchText, antiWindupText = "none";
  void add(CLI::App& command);
  /// Parses the profile texts and validates; throws std::invalid_argument.
  Scenario resolve() const;
};

}  // namespace sim
}  // namespace lazo
