#include "host/sim/scenario.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "firmware/core/command.hpp"
#include "host/cli/options.hpp"
#include "host/plant/plant_file.hpp"
#include "host/record/record_json.hpp"
#include "host/text/join.hpp"
#include "host/text/number_format.hpp"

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
  const auto v = cli::parseNumber(cell);
  if (!v) throw std::invalid_argument(option + ": '" + entry + "' is not t:value with numbers");
  return *v;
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
    if (t > kMaxDurationS) {
      throw std::invalid_argument(option + ": time in '" + entry + "' is beyond 86400 s");
    }
    profile.points.emplace_back(t, v);
  }
  if (profile.points.empty()) throw std::invalid_argument(option + ": empty profile");
  return profile;
}

uint32_t Scenario::samples() const {
  return static_cast<uint32_t>(std::floor(duration / board::kSamplePeriodS + 1e-9));
}

const std::vector<std::string>& wiringNames() {
  static const std::vector<std::string> kNames{"correct",        "a2-open",    "a2-on-c1",
                                               "c2-missing",     "c1-missing", "switch-floating",
                                               "pwm-unconnected"};
  return kNames;
}

namespace {

// The ladder as wired, with a load from the output node to ground (0: none).
lti::StateSpace wiredCircuit(Wiring wiring, const plant::RcLadder& l, double load) {
  lti::StateSpace s = plant::loadedModel(l, load);
  const double r1 = l.r1, r2 = l.r2, c1 = l.c1, c2 = l.c2;
  const double toLoad = load > 0 ? 1 / load : 0;  // S
  switch (wiring) {
    case Wiring::kA2OnC1:
      s.c << 1, 0;
      break;
    case Wiring::kC2Missing:
      // C1 through R1 alone: R2 leads to the ADC's input only (no current) and the load, so A2
      // is C1's voltage divided by R2 and the load; v2 is left as a state of no consequence.
      s.a << -1 / (r1 * c1) - (load > 0 ? 1 / ((r2 + load) * c1) : 0), 0, 0, 0;
      s.c << (load > 0 ? load / (r2 + load) : 1), 0;
      break;
    case Wiring::kC1Missing:
      // R1 and R2 in series into C2; v1 is left as a state of no consequence.
      s.a << 0, 0, 0, -1 / ((r1 + r2) * c2) - toLoad / c2;
      s.b << 0, 1 / ((r1 + r2) * c2);
      break;
    case Wiring::kPwmUnconnected:
      s.b << 0, 0;
      break;
    default:
      break;
  }
  return s;
}

}  // namespace

plant::PlantSchedule Scenario::circuitSchedule() const {
  return disturbances.schedule(plant, [w = wiring](const plant::LadderCondition& c) {
    return wiredCircuit(w, c.ladder, c.loadOhm);
  });
}

std::function<bool(double)> Scenario::switchLevel() const {
  if (wiring != Wiring::kSwitchFloating) {
    return [p = switchHigh](double t) { return p.at(t) > 0.5; };
  }
  // A floating CMOS input follows whatever it picks up: a new level every 50..550 ms, drawn from
  // a fixed sequence so that runs repeat.
  auto rng = std::make_shared<std::mt19937_64>(noiseSeed ^ 0x5DEECE66Dull);
  auto next = std::make_shared<double>(0.0);
  auto level = std::make_shared<bool>(false);
  return [rng, next, level](double t) {
    while (t >= *next) {
      *level = ((*rng)() & 1) != 0;
      *next += 0.05 + 0.5 * double((*rng)() % 1000) / 1000.0;
    }
    return *level;
  };
}

void Scenario::validate() const {
  if (!(duration > 0) || !std::isfinite(duration) || duration > kMaxDurationS) {
    throw std::invalid_argument("duration must be in (0, 86400] s");
  }
  if (samples() < 1) throw std::invalid_argument("duration must cover at least one 100-ms sample");
  plant.validate();
  checkDisturbances(disturbances, duration);
  if (!(supplyVolts >= 4.5 && supplyVolts <= 5.5)) {
    throw std::invalid_argument("the supply (--vcc) must lie in 4.5..5.5 V");
  }
  for (double v : {v1Initial, v2Initial}) {
    if (!std::isfinite(v) || v < -10 || v > 10) {
      throw std::invalid_argument("initial capacitor voltages must lie in -10..10 V");
    }
  }
}

SensorFault SensorFault::parse(const std::string& spec) {
  const std::string usage = "--a2-fault: '" + spec + "' is not T:open|short|stuck[:DURATION] (s)";
  std::vector<std::string> parts;
  std::istringstream in(spec);
  for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
  if (parts.size() < 2 || parts.size() > 3 || spec.back() == ':') {
    throw std::invalid_argument(usage);
  }
  const auto number = [&](const std::string& cell) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(cell, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != cell.size() || !std::isfinite(v)) throw std::invalid_argument(usage);
    return v;
  };
  SensorFault f;
  f.t = number(parts[0]);
  if (parts.size() == 3) f.duration = number(parts[2]);
  if (parts[1] == "open") {
    f.kind = Kind::kOpen;
  } else if (parts[1] == "short") {
    f.kind = Kind::kShort;
  } else if (parts[1] == "stuck") {
    f.kind = Kind::kStuck;
  } else {
    throw std::invalid_argument(usage);
  }
  if (f.t < 0 || f.t > 1e6 || (parts.size() == 3 && !(f.duration > 0 && f.duration <= 1e6))) {
    throw std::invalid_argument("--a2-fault: '" + spec +
                                "': T must lie in 0..1e6 s and DURATION in (0, 1e6] s");
  }
  return f;
}

std::function<double(double, double)> sensorModel(const Scenario& s) {
  const bool noisy = s.adcNoiseLsb > 0;
  auto rng = std::make_shared<std::mt19937_64>(s.noiseSeed);
  const bool floating = s.wiring == Wiring::kA2Open;
  if (!noisy && s.sensorFaults.empty() && !floating) return nullptr;
  const double sigma = noisy ? s.adcNoiseLsb * s.supplyVolts / board::kAdcSteps : 0.0;
  auto held = std::make_shared<double>(0.0);  // the last value converted outside a fault
  // A floating A2 reads the charge its sample-and-hold kept, which wanders with what the pin picks
  // up: a slow random walk over the range, not the circuit (seeded apart from the noise).
  auto pickUp = std::make_shared<std::mt19937_64>(s.noiseSeed ^ 0x9E3779B97F4A7C15ull);
  auto wander = std::make_shared<double>(0.4 * s.supplyVolts);
  const double supply = s.supplyVolts;
  return [rng, sigma, held, faults = s.sensorFaults, floating, pickUp, wander, supply](double volts,
                                                                                       double t) {
    if (floating) {
      std::normal_distribution<double> step(0, 0.02 * supply);
      *wander = std::min(supply, std::max(0.0, *wander + step(*pickUp)));
      volts = *wander;
    }
    if (sigma > 0) {
      std::normal_distribution<double> noise(0, sigma);
      volts += noise(*rng);  // drawn for every conversion: faults leave the sequence alone
    }
    const SensorFault* active = nullptr;
    for (const auto& f : faults) {
      if (f.activeAt(t)) active = &f;
    }
    if (!active) return *held = volts;
    if (active->kind == SensorFault::Kind::kOpen) return supply;
    if (active->kind == SensorFault::Kind::kShort) return 0.0;
    return *held;
  };
}

TimedBytes parseTimedBytes(const std::string& spec, const std::string& option) {
  const auto colon = spec.find(':');
  const auto parsed =
      colon == std::string::npos ? std::nullopt : cli::parseNumber(spec.substr(0, colon));
  const double t = parsed ? *parsed : -1;
  if (colon == std::string::npos || !(t >= 0) || t > kMaxDurationS || colon + 1 >= spec.size()) {
    throw std::invalid_argument(option + ": '" + spec + "' is not T:TEXT (T in s, >= 0)");
  }
  std::string bytes;
  for (size_t i = colon + 1; i < spec.size(); ++i) {
    if (spec[i] != '\\' || i + 1 >= spec.size()) {
      bytes += spec[i];
      continue;
    }
    const char e = spec[++i];
    if (e == 'n') {
      bytes += '\n';
    } else if (e == 'r') {
      bytes += '\r';
    } else if (e == 't') {
      bytes += '\t';
    } else if (e == '\\') {
      bytes += '\\';
    } else if (e == 'x' && i + 2 < spec.size() && std::isxdigit((unsigned char)spec[i + 1]) &&
               std::isxdigit((unsigned char)spec[i + 2])) {
      bytes += char(std::stoi(spec.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      throw std::invalid_argument(option + ": unknown escape '\\" + std::string(1, e) + "' in '" +
                                  spec + "' (use \\n \\r \\t \\\\ \\xNN)");
    }
  }
  return {t, bytes};
}

void ControllerOptions::add(CLI::App& c) {
  c.add_option("--settings", settingsFile,
               "Controller settings JSON (the output of `lazo design --json`, or a record), as if "
               "tuned and saved on the board")
      ->check(cli::inputFile(cli::kMaxSettingsBytes));
  c.add_option("--controller", controllerText,
               "The law that runs: " + text::joined(record::controllerKindNames(), " or ") +
                   " (the image's constants, or those of --settings)")
      ->check(CLI::IsMember(record::controllerKindNames()));
  std::string policies;
  for (const auto& n : record::antiWindupNames()) policies += (policies.empty() ? "" : ", ") + n;
  c.add_option("--anti-windup", antiWindupText, "The PI's anti-windup policy: " + policies)
      ->check(CLI::IsMember(record::antiWindupNames()));
  gainOption = c.add_option("--gain", gain, "The PI's gain K, V/V (keeps the zero unless --zero)")
                   ->transform(cli::number(1e-4, core::kMaxGainTimes1e4 * 1e-4, "V/V"));
  zeroOption = c.add_option("--zero", zero, "The PI's zero z0 of C(z) = K (z - z0)/(z - 1)")
                   ->transform(cli::number(0, 1));
  halfPeriodOption =
      c.add_option("--half-period", halfPeriod,
                   "The square wave's half period, s (0.1-s steps, 1..600; the lab's 6): saved "
                   "with the settings, as the bench link's `half S`; without --duration the run "
                   "lasts 8 half periods")
          ->transform(cli::number(1, 600, "s"));
}

std::optional<core::Settings> ControllerOptions::resolve(const core::Settings& image) const {
  core::Settings settings = image;
  bool saved = false;
  if (!settingsFile.empty()) {
    settings = record::readSettingsFile(settingsFile, image);
    saved = true;
  }
  if (!controllerText.empty()) {
    settings.controller.kind = record::controllerKindFromName(controllerText);
    saved = true;
  }
  if (!antiWindupText.empty()) {
    settings.controller.antiWindup = record::antiWindupFromName(antiWindupText);
    saved = true;
  }
  const bool gainGiven = gainOption && gainOption->count() > 0;
  const bool zeroGiven = zeroOption && zeroOption->count() > 0;
  if (gainGiven || zeroGiven) {
    const double k = gainGiven ? gain : record::gainOf(settings.controller);
    const double z = zeroGiven ? zero : record::zeroOf(settings.controller);
    const core::ControllerRecord pi = record::piRecord(k, z, settings.controller.antiWindup);
    settings.controller.piG0Q15 = pi.piG0Q15;
    settings.controller.piG1Q15 = pi.piG1Q15;
    saved = true;
  }
  if (halfPeriodOption && halfPeriodOption->count() > 0) {
    settings.squareHalfPeriodSamples = record::halfPeriodSamples(halfPeriod, "--half-period");
    saved = true;
  }
  if (!saved) return std::nullopt;
  return settings;
}

void LadderOptions::add(CLI::App& c, plant::RcLadder& l) {
  cli::addLadderParts(c, l.r1, l.r2, l.c1, l.c2, components);
  c.add_option("--plant", file,
               "Plant model JSON instead of the components (`lazo step-test -o`): simulated as "
               "the RC ladder with the model's poles")
      ->check(cli::inputFile());
}

std::string LadderOptions::resolve(plant::RcLadder& l) const {
  if (file.empty()) return "";
  for (const auto* o : components) {
    if (o && o->count() > 0) {
      throw std::invalid_argument("give one plant: --plant or the components (" + o->get_name() +
                                  ")");
    }
  }
  try {
    const plant::EquivalentLadder e = plant::equivalentLadder(plant::readPlantModel(file));
    l = e.ladder;
    return file + ": " + e.describe();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--plant: ") + e.what());
  }
}

void ScenarioOptions::add(CLI::App& c) {
  durationOption = c.add_option("--duration", scenario.duration,
                                "Simulated time, s (default 8 half periods of the square wave)")
                       ->transform(cli::number(0.1, kMaxDurationS, "s"))
                       ->capture_default_str();
  ladder.add(c, scenario.plant);
  c.add_option("--v1", scenario.v1Initial, "Initial voltage on C1, V")
      ->transform(cli::number(-10, 10, "V"))
      ->capture_default_str();
  c.add_option("--v2", scenario.v2Initial, "Initial voltage on C2 (the output), V")
      ->transform(cli::number(-10, 10, "V"))
      ->capture_default_str();
  c.add_option("--pot", potentiometerText,
               "Potentiometer voltage on A1, V: constant 'v' or profile 't:v,t:v,...' (default 0)")
      ->check(cli::nonEmpty());
  c.add_option("--switch", switchText,
               "Pin 7 level: 'low', 'high' or profile 't:0|1,...' (1 = HIGH = potentiometer; "
               "default low = square wave)")
      ->check(cli::nonEmpty());
  controller.add(c);
  c.add_option("--adc-noise", scenario.adcNoiseLsb,
               "Gaussian noise on A2, rms in ADC steps (5 V / 1024), the same in both boards")
      ->transform(cli::number(0, 100, "LSB"));
  c.add_option("--noise-seed", scenario.noiseSeed, "Seed of that noise")
      ->check(cli::integer(0, int64_t(1) << 53))
      ->capture_default_str();
  c.add_option("--send", sendTexts,
               "T:TEXT: send TEXT to the board's UART at T s (escapes \\n \\r \\t \\xNN), "
               "e.g. '20:k 2.4 0.9594\\n' (repeatable)");
  c.add_option("--reset-at", scenario.resets,
               "Reset the board (reset pin, as a program opening a UNO's port does) at T s: the "
               "live settings survive (repeatable)")
      ->transform(cli::number(0, kMaxDurationS, "s"));
  c.add_option("--power-cycle-at", scenario.powerCycles,
               "Power the board off and on at T s: RAM is lost, it starts from its EEPROM "
               "(repeatable)")
      ->transform(cli::number(0, kMaxDurationS, "s"));
  c.add_option("--vcc", scenario.supplyVolts,
               "The board's supply (USB: 4.75..5.25 V): the PWM's high level and the ADC's "
               "reference")
      ->transform(cli::number(4.5, 5.5, "V"))
      ->capture_default_str();
  c.add_option(
       "--wiring", wiringText,
       "Simulate a wiring mistake: " + text::joined(wiringNames(), ", ") + " (default correct)")
      ->check(CLI::IsMember(wiringNames()));
  disturbances.add(c);
  c.add_option("--a2-fault", faultTexts,
               "T:open|short|stuck[:DURATION]: the sensor on A2 fails at T s (open: reads full "
               "scale, short: 0 V, stuck: the last value held), for DURATION s or to the end "
               "(repeatable)");
}

Scenario ScenarioOptions::resolve(const core::Settings& image) const {
  Scenario s = scenario;
  s.image = image;
  s.plantSource = ladder.resolve(s.plant);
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
  s.saved = controller.resolve(image);
  // Four periods of the square wave the board runs (48 s for the seed's 6-s half period).
  if (!(durationOption && durationOption->count() > 0)) {
    s.duration = 8 * record::halfPeriodSeconds(s.settings().squareHalfPeriodSamples);
  }
  for (const auto& text : sendTexts) s.sends.push_back(parseTimedBytes(text, "--send"));
  for (const auto& send : s.sends) {
    if (send.t > s.duration) {
      throw std::invalid_argument("--send: time " + std::to_string(send.t) +
                                  " s lies after the run's end (--duration)");
    }
  }
  for (const auto& [option, times] : {std::make_pair("--reset-at", &s.resets),
                                      std::make_pair("--power-cycle-at", &s.powerCycles)}) {
    for (double t : *times) {
      if (t > s.duration) {
        throw std::invalid_argument(std::string(option) + ": " + text::formatNumber(t) +
                                    " s lies after the run's end (--duration)");
      }
    }
    std::sort(times->begin(), times->end());
  }
  if (!wiringText.empty()) {
    const auto& names = wiringNames();
    s.wiring = Wiring(std::find(names.begin(), names.end(), wiringText) - names.begin());
  }
  for (const auto& text : faultTexts) {
    s.sensorFaults.push_back(SensorFault::parse(text));
    if (s.sensorFaults.back().t > s.duration) {
      throw std::invalid_argument("--a2-fault: '" + text + "' begins after the run's end (" +
                                  text::formatNumber(s.duration) + " s, --duration)");
    }
  }
  s.disturbances = disturbances.resolve(s.duration);
  std::stable_sort(s.sensorFaults.begin(), s.sensorFaults.end(),
                   [](const SensorFault& a, const SensorFault& b) { return a.t < b.t; });
  std::stable_sort(s.sends.begin(), s.sends.end(),
                   [](const TimedBytes& a, const TimedBytes& b) { return a.t < b.t; });
  s.validate();
  return s;
}

}  // namespace sim
}  // namespace lazo
