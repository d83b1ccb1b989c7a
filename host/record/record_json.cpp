#include "host/record/record_json.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "firmware/core/crc16.hpp"
#include "firmware/core/names.hpp"
#include "host/io/json_file.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace record {

std::vector<std::string> namesOf(core::NameTable t) {
  std::vector<std::string> names;
  for (uint8_t i = 0; i < t.count; ++i) names.emplace_back(core::nameAt(t, i));
  return names;
}

namespace {

constexpr double kPwmVolts = board::kSupplyVolts / board::kPwmMaxCounts;  // V per PWM count

std::string nameOf(core::NameTable t, uint8_t i) {
  return i < t.count ? core::nameAt(t, i) : "?" + std::to_string(i);
}

uint8_t indexOf(core::NameTable t, const std::string& name, const std::string& what) {
  const int8_t i =
      core::findName(t, name.data(), uint8_t(std::min<size_t>(name.size(), UINT8_MAX)));
  if (i < 0 || name.size() > UINT8_MAX) {
    std::string options;
    for (const auto& n : namesOf(t)) options += (options.empty() ? "" : ", ") + n;
    throw std::invalid_argument(what + " must be one of " + options + ", got '" + name + "'");
  }
  return uint8_t(i);
}

double number(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw std::invalid_argument(where + key + " is missing");
  const auto& v = j[key];
  if (!v.is_number()) throw std::invalid_argument(where + key + " is not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw std::invalid_argument(where + key + " is not finite");
  return d;
}

// An integer field, range-checked before any conversion (a value past 2^31 wrapped into range).
int64_t integer(const nlohmann::json& j, const char* key, const std::string& where, int64_t lo,
                int64_t hi) {
  const auto& v = j[key];
  if (!v.is_number_integer()) throw std::invalid_argument(where + key + " is not an integer");
  const bool fits = v.is_number_unsigned() ? v.get<uint64_t>() <= uint64_t(hi)
                                           : v.get<int64_t>() >= lo && v.get<int64_t>() <= hi;
  if (!fits) {
    throw std::invalid_argument(where + key + " = " + v.dump() + " lies outside " +
                                std::to_string(lo) + ".." + std::to_string(hi));
  }
  return v.get<int64_t>();
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// One constant to its format: round(value x 2^fraction) within int16_t.
int16_t quantise(double value, int fraction, const std::string& name) {
  const double q = std::round(value * std::ldexp(1.0, fraction));
  if (!std::isfinite(q) || q < -32768 || q > 32767) {
    throw std::invalid_argument("state feedback: " + name + " = " + fixed(value, 6) +
                                " does not fit its fixed-point format (Q" +
                                std::to_string(fraction) + ", |x| < " +
                                fixed(std::ldexp(1.0, 15 - fraction), 4) + ")");
  }
  return int16_t(q);
}

// Kr per SignalQ1 of reference (1024/2046 LSB), gy per half LSB of output.
constexpr double kReferenceLsbPerQ1 = double(board::kAdcSteps) / (2 * board::kAdcMaxCounts);

}  // namespace

core::StateFeedbackConstants toFixedPoint(const StateFeedbackValues& v) {
  core::StateFeedbackConstants c;
  for (int i = 0; i < 4; ++i) c.aMinusI[i] = quantise(v.aMinusI[i], 14, "A - I");
  for (int i = 0; i < 2; ++i) c.b[i] = quantise(v.b[i], 15, "B");
  for (int i = 0; i < 2; ++i) c.m[i] = quantise(v.m[i], 15, "M");
  c.md = quantise(v.m[2], 15, "M (disturbance)");
  for (int i = 0; i < 3; ++i) c.p[i] = quantise(v.p[i], 10, "P row");
  c.kr = quantise(v.kr * kReferenceLsbPerQ1, 8, "Kr");
  c.gy = quantise(v.gy / 2, 8, "gy");
  return c;
}

StateFeedbackValues fromFixedPoint(const core::StateFeedbackConstants& c) {
  StateFeedbackValues v;
  for (int i = 0; i < 4; ++i) v.aMinusI[i] = std::ldexp(c.aMinusI[i], -14);
  for (int i = 0; i < 2; ++i) v.b[i] = std::ldexp(c.b[i], -15);
  for (int i = 0; i < 2; ++i) v.m[i] = std::ldexp(c.m[i], -15);
  v.m[2] = std::ldexp(c.md, -15);
  for (int i = 0; i < 3; ++i) v.p[i] = std::ldexp(c.p[i], -10);
  v.kr = std::ldexp(c.kr, -8) / kReferenceLsbPerQ1;
  v.gy = std::ldexp(c.gy, -8) * 2;
  return v;
}

double gainOf(const core::ControllerRecord& r) {
  return core::gainQ15ToVoltsPerVolt(r.piG0Q15);
}

double zeroOf(const core::ControllerRecord& r) {
  return r.piG0Q15 == 0 ? 0.0 : -double(r.piG1Q15) / double(r.piG0Q15);
}

core::ControllerRecord piRecord(double gain, double zero, core::AntiWindup policy) {
  if (!std::isfinite(gain) || !core::fitsGainQ15(gain)) {
    throw std::invalid_argument("the PI gain K = " + fixed(gain, 4) +
                                " V/V does not fit the firmware's Q15 gains (|K| < 4.01 V/V)");
  }
  if (!(gain > 0)) {
    throw std::invalid_argument("the PI gain K = " + fixed(gain, 4) + " V/V must be positive");
  }
  if (!(zero >= 0 && zero <= 1)) {
    throw std::invalid_argument("the PI zero z0 = " + fixed(zero, 5) + " must lie in 0..1");
  }
  core::ControllerRecord r = core::defaultControllerRecord();
  r.antiWindup = policy;
  r.piG0Q15 = core::voltsPerVoltToGainQ15(gain);
  r.piG1Q15 = core::voltsPerVoltToGainQ15(-gain * zero);
  return r;
}

namespace {
nlohmann::json stateFeedbackJson(const core::StateFeedbackConstants& c) {
  const StateFeedbackValues v = fromFixedPoint(c);
  nlohmann::json q = nlohmann::json::array();
  for (size_t i = 0; i < sizeof c / 2; ++i) q.push_back(reinterpret_cast<const int16_t*>(&c)[i]);
  return {{"a_minus_i", {v.aMinusI[0], v.aMinusI[1], v.aMinusI[2], v.aMinusI[3]}},
          {"b", {v.b[0], v.b[1]}},
          {"m", {v.m[0], v.m[1], v.m[2]}},
          {"p_row", {v.p[0], v.p[1], v.p[2]}},
          {"kr", v.kr},
          {"gy", v.gy},
          {"fixed_point", q},
          {"crc", core::crc16(&c, sizeof c)}};
}

template <size_t N>
void readArray(const nlohmann::json& j, const char* key, double (&out)[N]) {
  if (!j.contains(key)) {
    throw std::invalid_argument(std::string("settings: state_feedback.") + key + " is missing");
  }
  const auto& a = j[key];
  if (!a.is_array() || a.size() != N) {
    throw std::invalid_argument(std::string("settings: state_feedback.") + key + " must have " +
                                std::to_string(N) + " numbers");
  }
  for (size_t i = 0; i < N; ++i) {
    if (!a[i].is_number() || !std::isfinite(a[i].get<double>())) {
      throw std::invalid_argument(std::string("settings: state_feedback.") + key +
                                  " holds something that is not a finite number");
    }
    out[i] = a[i].get<double>();
  }
}
}  // namespace

nlohmann::json toJson(const core::Settings& s) {
  const core::ControllerRecord& c = s.controller;
  const double g0 = core::gainQ15ToVoltsPerVolt(c.piG0Q15);
  const double g1 = core::gainQ15ToVoltsPerVolt(c.piG1Q15);
  return {{"format", "lazo-settings"},
          {"version", c.format},
          {"controller", controllerKindName(c.kind)},
          {"ts", c.samplePeriodMs / 1000.0},
          {"anti_windup", antiWindupName(c.antiWindup)},
          {"u_min", c.pwmMin * core::kFullScaleVolts / core::kPwmMaxCounts},
          {"u_max", c.pwmMax * core::kFullScaleVolts / core::kPwmMaxCounts},
          {"pi",
           {{"gain", g0},
            {"zero", zeroOf(c)},
            {"g0", g0},
            {"g1", g1},
            {"g0_q15", c.piG0Q15},
            {"g1_q15", c.piG1Q15}}},
          {"state_feedback", stateFeedbackJson(c.stateFeedback)},
          {"reference", referenceSourceName(s.reference)},
          {"fixed_reference", s.fixedReferenceQ1 * core::kFullScaleVolts / 2 / core::kAdcMaxCounts},
          {"telemetry", telemetryFormatName(s.telemetry)},
          {"square_half_period", halfPeriodSeconds(s.squareHalfPeriodSamples)}};
}

double halfPeriodSeconds(uint16_t samples) {
  return samples * board::kSamplePeriodS;
}

uint16_t halfPeriodSamples(double seconds, const std::string& what) {
  const double samples = seconds / board::kSamplePeriodS;
  const double whole = std::round(samples);
  if (!std::isfinite(seconds) || std::fabs(samples - whole) > 1e-6 ||
      whole < core::kSquareHalfPeriodMinSamples || whole > core::kSquareHalfPeriodMaxSamples) {
    throw std::invalid_argument(what + " " + text::formatNumber(seconds, 6) +
                                " s is not a whole number of 0.1-s samples in " +
                                fixed(halfPeriodSeconds(core::kSquareHalfPeriodMinSamples), 1) +
                                ".." +
                                fixed(halfPeriodSeconds(core::kSquareHalfPeriodMaxSamples), 1) +
                                " s (the firmware's square wave)");
  }
  return uint16_t(whole);
}

namespace {

/// The "pi" object's gain and zero into c's PI gains; g0, g1 and their Q15 values, when given,
/// must be what gain and zero give.
void readPi(const nlohmann::json& pi, core::ControllerRecord& c) {
  if (!pi.is_object()) throw std::invalid_argument("settings: pi is not an object");
  double gain, zero;
  if (pi.contains("gain") || pi.contains("zero")) {
    gain = number(pi, "gain", "settings: pi.");
    zero = number(pi, "zero", "settings: pi.");
  } else {
    gain = number(pi, "g0", "settings: pi.");
    zero = -number(pi, "g1", "settings: pi.") / gain;
  }
  const core::ControllerRecord pr = piRecord(gain, zero, c.antiWindup);
  // g0, g1 and their Q15 values beside gain and zero are the same PI written out: each must be
  // what gain and zero give (g0 and g1 within half a Q15 step, as toJson() rounds them).
  const double halfStep = core::gainQ15ToVoltsPerVolt(1) / 2 + 1e-12;
  for (const auto& [key, value] : {std::pair<const char*, int16_t>{"g0", pr.piG0Q15},
                                   std::pair<const char*, int16_t>{"g1", pr.piG1Q15}}) {
    if (!pi.contains(key)) continue;
    const double given = number(pi, key, "settings: pi.");
    const double expected = core::gainQ15ToVoltsPerVolt(value);
    if (std::fabs(given - expected) > halfStep) {
      throw std::invalid_argument(std::string("settings: pi.") + key + " = " + pi[key].dump() +
                                  " is not what gain and zero give (" + fixed(expected, 6) + ")");
    }
  }
  for (const auto& [key, value] : {std::pair<const char*, int16_t>{"g0_q15", pr.piG0Q15},
                                   std::pair<const char*, int16_t>{"g1_q15", pr.piG1Q15}}) {
    if (pi.contains(key) && integer(pi, key, "settings: pi.", -32768, 32767) != value) {
      throw std::invalid_argument(std::string("settings: pi.") + key + " = " + pi[key].dump() +
                                  " is not what gain and zero give (" + std::to_string(value) +
                                  ")");
    }
  }
  c.piG0Q15 = pr.piG0Q15;
  c.piG1Q15 = pr.piG1Q15;
}

/// The "state_feedback" object's values into c's fixed-point constants; the constants and their
/// CRC, when given, must be what the values give.
void readStateFeedback(const nlohmann::json& sf, core::ControllerRecord& c) {
  if (!sf.is_object()) throw std::invalid_argument("settings: state_feedback is not an object");
  StateFeedbackValues v;
  readArray(sf, "a_minus_i", v.aMinusI);
  readArray(sf, "b", v.b);
  readArray(sf, "m", v.m);
  readArray(sf, "p_row", v.p);
  v.kr = number(sf, "kr", "settings: state_feedback.");
  v.gy = number(sf, "gy", "settings: state_feedback.");
  c.stateFeedback = toFixedPoint(v);
  // The fixed-point constants and their CRC beside the values are the same record written
  // out: each must be what the values give.
  const auto* q = reinterpret_cast<const int16_t*>(&c.stateFeedback);
  constexpr size_t kConstants = sizeof c.stateFeedback / 2;
  if (sf.contains("fixed_point")) {
    const auto& fp = sf["fixed_point"];
    if (!fp.is_array() || fp.size() != kConstants) {
      throw std::invalid_argument("settings: state_feedback.fixed_point must have " +
                                  std::to_string(kConstants) + " integers");
    }
    for (size_t i = 0; i < kConstants; ++i) {
      const nlohmann::json cell = {{"fixed_point", fp[i]}};
      const int64_t given =
          integer(cell, "fixed_point", "settings: state_feedback.", -32768, 32767);
      if (given != q[i]) {
        throw std::invalid_argument("settings: state_feedback.fixed_point[" + std::to_string(i) +
                                    "] = " + std::to_string(given) +
                                    " is not what the values give (" + std::to_string(q[i]) + ")");
      }
    }
  }
  if (sf.contains("crc")) {
    const uint16_t crc = core::crc16(&c.stateFeedback, sizeof c.stateFeedback);
    if (integer(sf, "crc", "settings: state_feedback.", 0, 65535) != crc) {
      throw std::invalid_argument("settings: state_feedback.crc = " + sf["crc"].dump() +
                                  " is not the CRC of its constants (" + std::to_string(crc) +
                                  "): the file was changed by hand, or is damaged");
    }
  }
}

}  // namespace

core::Settings settingsFromJson(const nlohmann::json& j, const core::Settings& base) {
  if (!j.is_object()) throw std::invalid_argument("settings: not a JSON object");
  if (!j.contains("format") || j["format"] != "lazo-settings") {
    throw std::invalid_argument("settings: \"format\" must be \"lazo-settings\"");
  }
  // Version 2 is version 3 without the square wave's half period: read, keeping the base's.
  const auto versionIs = [&](uint64_t v) {
    return j["version"].is_number_unsigned() ? j["version"].get<uint64_t>() == v
                                             : j["version"].get<int64_t>() == int64_t(v);
  };
  if (!j.contains("version") || !j["version"].is_number_integer() ||
      !(versionIs(core::kRecordFormat) || versionIs(core::kRecordFormat - 1))) {
    throw std::invalid_argument(
        "settings: \"version\" must be " + std::to_string(core::kRecordFormat) + " (or " +
        std::to_string(core::kRecordFormat - 1) + ", before the square wave's half period)");
  }
  core::Settings s = base;
  core::ControllerRecord& c = s.controller;
  // The law and its constants are the record: never taken from the base unsaid (a file without
  // them would put the image's defaults on a board tuned otherwise).
  if (!j.contains("controller") || !j["controller"].is_string()) {
    throw std::invalid_argument("settings: \"controller\" (pi or state-feedback) is missing");
  }
  c.kind = core::ControllerKind(
      indexOf(core::kControllerKindNames, j["controller"].get<std::string>(), "controller"));
  const char* constants = c.kind == core::ControllerKind::kPi ? "pi" : "state_feedback";
  if (!j.contains(constants)) {
    throw std::invalid_argument(std::string("settings: the ") + j["controller"].get<std::string>() +
                                " controller's constants, \"" + constants + "\", are missing");
  }
  if (j.contains("ts")) {
    const std::string why = whyFirmwareCannotSample(number(j, "ts", "settings: "));
    if (!why.empty()) throw std::invalid_argument("settings: " + why);
  }
  if (j.contains("anti_windup")) {
    c.antiWindup = antiWindupFromName(j["anti_windup"].get<std::string>());
  }
  for (const char* key : {"u_min", "u_max"}) {
    if (!j.contains(key)) continue;
    const double v = number(j, key, "settings: ");
    if (v < 0 || v > core::kFullScaleVolts) {
      throw std::invalid_argument(std::string("settings: ") + key + " must lie in 0..5 V");
    }
    const uint8_t counts = uint8_t(std::lround(v * core::kPwmMaxCounts / core::kFullScaleVolts));
    (std::strcmp(key, "u_min") == 0 ? c.pwmMin : c.pwmMax) = counts;
  }
  if (c.pwmMin >= c.pwmMax) throw std::invalid_argument("settings: u_min must be below u_max");
  if (j.contains("pi")) readPi(j["pi"], c);
  if (j.contains("state_feedback")) readStateFeedback(j["state_feedback"], c);
  if (j.contains("reference")) {
    s.reference = core::ReferenceSource(
        indexOf(core::kReferenceSourceNames, j["reference"].get<std::string>(), "reference"));
  }
  if (j.contains("fixed_reference")) {
    const double r = number(j, "fixed_reference", "settings: ");
    if (r < 0 || r > core::kFullScaleVolts) {
      throw std::invalid_argument("settings: fixed_reference must lie in 0..5 V");
    }
    s.fixedReferenceQ1 = int16_t(std::lround(r * 2 * core::kAdcMaxCounts / core::kFullScaleVolts));
  }
  if (j.contains("telemetry")) {
    s.telemetry = core::TelemetryFormat(
        indexOf(core::kTelemetryFormatNames, j["telemetry"].get<std::string>(), "telemetry"));
  }
  if (j.contains("square_half_period")) {
    s.squareHalfPeriodSamples = halfPeriodSamples(number(j, "square_half_period", "settings: "),
                                                  "settings: square_half_period");
  }
  const std::string why = whyFirmwareCannotRun(s.controller, board::kSamplePeriodS);
  if (!why.empty()) throw std::invalid_argument("settings: " + why);
  if (core::checkSettings(s) != core::RecordProblem::kOk) {
    throw std::invalid_argument("settings: not a record the firmware can run");
  }
  return s;
}

core::Settings readSettingsFile(const std::string& path, const core::Settings& base) {
  nlohmann::json j = io::readJsonFile(path);
  if (j.is_object() && !j.contains("record") && j.contains("record_problem") &&
      j["record_problem"].is_string()) {
    throw std::invalid_argument(path + ": the design holds no controller record: " +
                                j["record_problem"].get<std::string>());
  }
  if (j.is_object() && j.contains("record")) j = j["record"];
  try {
    return settingsFromJson(j, base);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

std::string designCaveat(const std::string& path) {
  const nlohmann::json j = io::readJsonFile(path);
  if (!j.is_object() || !j.contains("feasible") || j["feasible"] != false) return "";
  std::string why = "its design does not meet its specs";
  if (j.contains("conflicts") && j["conflicts"].is_array() && !j["conflicts"].empty() &&
      j["conflicts"][0].is_string()) {
    why += " (" + j["conflicts"][0].get<std::string>() + ")";
  }
  return why;
}

std::string describe(const core::ControllerRecord& r) {
  std::ostringstream o;
  if (r.kind == core::ControllerKind::kStateFeedback) {
    const StateFeedbackValues v = fromFixedPoint(r.stateFeedback);
    // K = -p[0..1] after the correction's share: the gains that matter to a reader are Kr, gy.
    o << "state feedback Kr = " << fixed(v.kr, 3) << ", gy = " << fixed(v.gy, 3) << ", P row ["
      << fixed(v.p[0], 3) << ", " << fixed(v.p[1], 3) << ", " << fixed(v.p[2], 3)
      << "], observer M [" << fixed(v.m[0], 4) << ", " << fixed(v.m[1], 4) << ", "
      << fixed(v.m[2], 6) << "] (constants CRC " << core::crc16(&r.stateFeedback, 28) << ")";
    return o.str();
  }
  o << "PI K = " << fixed(gainOf(r), 4) << ", z0 = " << fixed(zeroOf(r), 5) << " (Q15 " << r.piG0Q15
    << ", " << r.piG1Q15 << "), anti-windup " << antiWindupName(r.antiWindup);
  if (r.pwmMin != 0 || r.pwmMax != core::kPwmMaxCounts) {
    o << ", u in " << fixed(r.pwmMin * kPwmVolts, 2) << ".." << fixed(r.pwmMax * kPwmVolts, 2)
      << " V";
  }
  return o.str();
}

bool isSeedController(const core::ControllerRecord& r) {
  const core::ControllerRecord seed = piRecord(kSeedGain, kSeedZero, core::AntiWindup::kNone);
  return r.kind == core::ControllerKind::kPi && r.antiWindup == core::AntiWindup::kNone &&
         r.piG0Q15 == seed.piG0Q15 && r.piG1Q15 == seed.piG1Q15 && r.pwmMin == 0 &&
         r.pwmMax == core::kPwmMaxCounts;
}

std::array<uint8_t, board::kEepromBytes> eepromWith(const core::Settings& s) {
  std::array<uint8_t, board::kEepromBytes> e;
  e.fill(0xFF);
  core::EepromSlot slot;
  slot.sequence = 1;
  slot.settings = s;
  slot.crc = core::crc16(&slot, sizeof slot - sizeof slot.crc);
  std::memcpy(e.data(), &slot, sizeof slot);
  return e;
}

std::string antiWindupName(core::AntiWindup a) {
  return nameOf(core::kAntiWindupNames, uint8_t(a));
}
core::AntiWindup antiWindupFromName(const std::string& name) {
  return core::AntiWindup(indexOf(core::kAntiWindupNames, name, "anti-windup"));
}
std::vector<std::string> antiWindupNames() {
  return namesOf(core::kAntiWindupNames);
}
std::string referenceSourceName(core::ReferenceSource s) {
  return nameOf(core::kReferenceSourceNames, uint8_t(s));
}
std::string telemetryFormatName(core::TelemetryFormat f) {
  return nameOf(core::kTelemetryFormatNames, uint8_t(f));
}
std::string controllerKindName(core::ControllerKind k) {
  return nameOf(core::kControllerKindNames, uint8_t(k));
}
core::ControllerKind controllerKindFromName(const std::string& name) {
  return core::ControllerKind(indexOf(core::kControllerKindNames, name, "controller"));
}
std::vector<std::string> controllerKindNames() {
  return namesOf(core::kControllerKindNames);
}

std::string whyFirmwareCannotSample(double ts) {
  if (std::fabs(ts * 1000 - board::kSamplePeriodMs) <= 1e-6) return "";
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "Ts = %g s is not the firmware's %g s (it samples every %u ms): redesign with "
                "--ts %g",
                ts, board::kSamplePeriodS, unsigned(board::kSamplePeriodMs), board::kSamplePeriodS);
  return buf;
}

std::string whyFirmwareCannotRun(const core::ControllerRecord& r, double ts) {
  const std::string sampling = whyFirmwareCannotSample(ts);
  if (!sampling.empty()) return sampling;
  switch (core::checkRecord(r)) {
    case core::RecordProblem::kOk:
      return "";
    case core::RecordProblem::kFormat:
      return "the record's format " + std::to_string(r.format) + " is not the firmware's " +
             std::to_string(core::kRecordFormat);
    case core::RecordProblem::kKind:
      return "the controller kind " + std::to_string(unsigned(r.kind)) + " is unknown";
    case core::RecordProblem::kAntiWindup:
      return "the anti-windup policy " + std::to_string(unsigned(r.antiWindup)) + " is unknown";
    case core::RecordProblem::kSamplePeriod:
      return whyFirmwareCannotSample(r.samplePeriodMs / 1000.0);
    case core::RecordProblem::kLimits:
      return "the output limits (PWM " + std::to_string(r.pwmMin) + ".." +
             std::to_string(r.pwmMax) + ") leave no PWM count between them";
    default:
      return "the PI's K and z0 are outside the firmware's 0 < K < 4.01 V/V, 0 <= z0 <= 1";
  }
}

}  // namespace record
}  // namespace lazo
