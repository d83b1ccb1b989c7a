#include "host/sim/disturbance_options.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "host/cli/options.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace sim {

namespace {

using Kind = plant::Disturbance::Kind;

struct Range {
  double lo, hi;
  const char* unit;
};

Range rangeOf(const plant::Disturbance& d) {
  using plant::LadderPart;
  if (d.kind == Kind::kInputOffset) return {-kMaxInputOffsetVolts, kMaxInputOffsetVolts, "V"};
  if (d.kind == Kind::kPart && (d.part == LadderPart::kC1 || d.part == LadderPart::kC2)) {
    return {cli::kMinFarad, cli::kMaxFarad, "F"};
  }
  return {cli::kMinOhm, cli::kMaxOhm, "Ohm"};
}

std::string syntaxOf(const std::string& option) {
  if (option == "--load") return "R@T (R in Ohm, T in s; e.g. 100k@20)";
  if (option == "--input-offset") return "V@T (V in volts, T in s; e.g. 0.2@20)";
  return "NAME=VALUE@T (NAME R1, C1, R2 or C2; VALUE in Ohm or F; T in s; e.g. R2=22k@20)";
}

void checkRange(const std::string& option, const std::string& spec, const plant::Disturbance& d) {
  const Range r = rangeOf(d);
  if (!(d.value >= r.lo && d.value <= r.hi)) {
    throw std::invalid_argument(option + ": the value in '" + spec + "' is outside " +
                                text::formatNumber(r.lo) + ".." + text::formatNumber(r.hi) + " " +
                                r.unit);
  }
  if (!(d.t >= 0 && d.t <= cli::kMaxDurationS)) {
    throw std::invalid_argument(option + ": the time in '" + spec + "' is outside 0..86400 s");
  }
}

std::string optionOf(const plant::Disturbance& d) {
  return d.kind == Kind::kLoad          ? "--load"
         : d.kind == Kind::kInputOffset ? "--input-offset"
                                        : "--part";
}

}  // namespace

plant::Disturbance parseDisturbance(const std::string& option, const std::string& spec) {
  const std::string usage = option + ": '" + spec + "' is not " + syntaxOf(option);
  const auto at = spec.rfind('@');
  if (at == std::string::npos || spec.find('@') != at) throw std::invalid_argument(usage);
  plant::Disturbance d;
  d.kind = option == "--load"           ? Kind::kLoad
           : option == "--input-offset" ? Kind::kInputOffset
                                        : Kind::kPart;
  std::string valueText = spec.substr(0, at);
  if (d.kind == Kind::kPart) {
    const auto eq = valueText.find('=');
    if (eq == std::string::npos) throw std::invalid_argument(usage);
    std::string name = valueText.substr(0, eq);
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return char(std::toupper(c)); });
    const char* names[] = {"R1", "C1", "R2", "C2"};
    const auto found = std::find(std::begin(names), std::end(names), name);
    if (found == std::end(names)) {
      throw std::invalid_argument(option + ": '" + valueText.substr(0, eq) + "' in '" + spec +
                                  "' is not a part of the ladder (R1, C1, R2, C2)");
    }
    d.part = plant::LadderPart(found - std::begin(names));
    valueText = valueText.substr(eq + 1);
  }
  const auto value = cli::parseNumber(valueText);
  const auto t = cli::parseNumber(spec.substr(at + 1));
  if (!value || !t) throw std::invalid_argument(usage);
  d.value = *value;
  d.t = *t;
  checkRange(option, spec, d);
  return d;
}

void checkDisturbances(const plant::Disturbances& d, double duration) {
  double last = 0;
  for (const auto& e : d.events) {
    const std::string spec = e.describe() + " at " + text::formatNumber(e.t) + " s";
    checkRange(optionOf(e), spec, e);
    if (e.t > duration) {
      throw std::invalid_argument(optionOf(e) + ": " + spec + " lies after the run's end (" +
                                  text::formatNumber(duration) + " s, --duration)");
    }
    if (e.t < last) throw std::invalid_argument("disturbances: events out of time order");
    last = e.t;
  }
}

std::string describe(const plant::Disturbances& d) {
  std::string out;
  for (const auto& e : d.events) {
    out += (out.empty() ? "" : "; ") + e.describe() + " at " + text::formatNumber(e.t) + " s";
  }
  return out;
}

nlohmann::json toJson(const plant::Disturbances& d) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& e : d.events) {
    nlohmann::json x = {{"kind", e.kindName()},
                        {"t", e.t},
                        {"value", e.value},
                        {"unit", rangeOf(e).unit},
                        {"description", e.describe()}};
    if (e.kind == Kind::kPart) x["part"] = plant::partName(e.part);
    j.push_back(x);
  }
  return j;
}

std::string plotLabel(const plant::Disturbance& d) {
  std::string what = d.describe();
  const std::string across = " across C2";
  if (what.size() > across.size() &&
      what.compare(what.size() - across.size(), across.size(), across) == 0) {
    what.resize(what.size() - across.size());
  }
  return what + " at " + text::formatNumber(d.t) + " s";
}

void DisturbanceOptions::add(CLI::App& c) {
  const auto check = [](const char* option) {
    return CLI::Validator(
        [option](std::string& text) -> std::string {
          try {
            parseDisturbance(option, text);
          } catch (const std::invalid_argument& e) {
            return e.what();
          }
          return "";
        },
        "");
  };
  c.add_option("--load", loads,
               "R@T: a resistor R (1..1e8 Ohm, SI suffix: 100k) across C2, from the output to "
               "ground, from T s on (repeatable; a later one replaces it)")
      ->check(check("--load"));
  c.add_option("--input-offset", offsets,
               "V@T: V (-5..5 V) added to the plant's input after the PWM from T s on "
               "(repeatable; e.g. -0.2@20)")
      ->check(check("--input-offset"));
  c.add_option("--part", parts,
               "NAME=VALUE@T: the ladder's R1, C1, R2 or C2 becomes VALUE (1..1e8 Ohm, "
               "1p..10 F) at T s, the capacitor voltages kept (repeatable)")
      ->check(check("--part"));
}

plant::Disturbances DisturbanceOptions::resolve(double duration) const {
  plant::Disturbances d;
  for (const auto& [option, texts] :
       {std::make_pair("--load", &loads), std::make_pair("--input-offset", &offsets),
        std::make_pair("--part", &parts)}) {
    for (const auto& text : *texts) {
      d.events.push_back(parseDisturbance(option, text));
      if (d.events.back().t > duration) {
        throw std::invalid_argument(std::string(option) + ": '" + text +
                                    "' lies after the run's end (" + text::formatNumber(duration) +
                                    " s, --duration)");
      }
    }
  }
  std::stable_sort(
      d.events.begin(), d.events.end(),
      [](const plant::Disturbance& a, const plant::Disturbance& b) { return a.t < b.t; });
  return d;
}

}  // namespace sim
}  // namespace lazo
