#include "host/sim/scenario.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lazo {
namespace sim {

double Profile::at(double t) const {
  if (points.empty()) return 0;
  double value = points.front().second;
  for (const auto& p : points) {
    if (p.first > t) break;
    value = p.second;
  }
  return value;
}

namespace {

double parseNumber(const std::string& cell, const std::string& option, const std::string& entry) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(cell, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != cell.size() || !std::isfinite(v)) {
    throw std::invalid_argument(option + ": '" + entry + "' is not t:value with numbers");
  }
  return v;
}

}  // namespace

Profile Profile::parse(const std::string& text, const std::string& option, double lo, double hi) {
  Profile profile;
  if (!text.empty() && text.back() == ',') {
    throw std::invalid_argument(option + ": '" + text + "' ends with a comma");
  }
  std::istringstream in(text);
  std::string entry;
  while (std::getline(in, entry, ',')) {
    const auto colon = entry.find(':');
    double t = 0, v = 0;
    if (colon == std::string::npos) {
      if (!profile.points.empty() || text.find(',') != std::string::npos) {
        throw std::invalid_argument(option + ": '" + entry + "' is not t:value");
      }
      v = parseNumber(entry, option, entry);
    } else {
      t = parseNumber(entry.substr(0, colon), option, entry);
      v = parseNumber(entry.substr(colon + 1), option, entry);
    }
    if (t < 0) throw std::invalid_argument(option + ": time " + entry + " is negative");
    if (!profile.points.empty() && t <= profile.points.back().first) {
      throw std::invalid_argument(option + ": times must increase ('" + entry + "')");
    }
    if (v < lo || v > hi) {
      std::ostringstream m;
      m << option << ": value in '" << entry << "' is outside " << lo << ".." << hi;
      throw std::invalid_argument(m.str());
    }
    profile.points.emplace_back(t, v);
  }
  if (profile.points.empty()) throw std::invalid_argument(option + ": empty profile");
  return profile;
}

uint32_t Scenario::samples() const {
  return static_cast<uint32_t>(std::floor(duration * 10 + 1e-9));
}

void Scenario::validate() const {
  if (!(duration > 0) || !std::isfinite(duration) || duration > 1e6) {
    throw std::invalid_argument("duration must be in (0, 1e6] s");
  }
  if (samples() < 1) throw std::invalid_argument("duration must cover at least one 100-ms sample");
  plant.validate();
  for (double v : {v1Initial, v2Initial}) {
    if (!std::isfinite(v) || v < -10 || v > 10) {
      throw std::invalid_argument("initial capacitor voltages must lie in -10..10 V");
    }
  }
}

const char* antiWindupName(core::AntiWindup mode) {
  switch (mode) {
    case core::AntiWindup::kNone:
      return "none";
    case core::AntiWindup::kClampState:
      return "clamp-state";
    case core::AntiWindup::kConditional:
      return "conditional";
  }
  return "?";
}

void ScenarioOptions::add(CLI::App& c) {
  c.add_option("--duration", scenario.duration, "Simulated time, s")->capture_default_str();
  c.add_option("--r1", scenario.plant.r1, "R1, Ohm")->capture_default_str();
  c.add_option("--r2", scenario.plant.r2, "R2, Ohm")->capture_default_str();
  c.add_option("--c1", scenario.plant.c1, "C1, F")->capture_default_str();
  c.add_option("--c2", scenario.plant.c2, "C2, F")->capture_default_str();
  c.add_option("--v1", scenario.v1Initial, "Initial voltage on C1, V")->capture_default_str();
  c.add_option("--v2", scenario.v2Initial, "Initial voltage on C2 (the output), V")
      ->capture_default_str();
  c.add_option("--pot", potentiometerText,
               "Potentiometer voltage on A1, V: constant 'v' or profile 't:v,t:v,...' (default 0)");
  c.add_option("--switch", switchText,
               "Pin 7 level: 'low', 'high' or profile 't:0|1,...' (1 = HIGH = potentiometer; "
               "default low = square wave)");
  c.add_option("--anti-windup", antiWindupText,
               "PI state policy: none (seed firmware), clamp-state, conditional")
      ->check(CLI::IsMember({"none", "clamp-state", "conditional"}))
      ->capture_default_str();
}

Scenario ScenarioOptions::resolve() const {
  Scenario s = scenario;
  if (!potentiometerText.empty())
    s.potentiometer = Profile::parse(potentiometerText, "--pot", 0, 5);
  if (switchText == "low" || switchText == "LOW") {
    s.switchHigh = Profile{{{0.0, 0.0}}};
  } else if (switchText == "high" || switchText == "HIGH") {
    s.switchHigh = Profile{{{0.0, 1.0}}};
  } else if (!switchText.empty()) {
    s.switchHigh = Profile::parse(switchText, "--switch", 0, 1);
    for (const auto& p : s.switchHigh.points) {
      if (p.second != 0 && p.second != 1) {
        throw std::invalid_argument("--switch: levels are 0 (LOW) or 1 (HIGH)");
      }
    }
  }
  if (antiWindupText == "clamp-state") s.antiWindup = core::AntiWindup::kClampState;
  if (antiWindupText == "conditional") s.antiWindup = core::AntiWindup::kConditional;
  s.validate();
  return s;
}

}  // namespace sim
}  // namespace lazo
