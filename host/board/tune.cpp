#include "host/board/tune.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "firmware/core/command.hpp"
#include "firmware/core/crc16.hpp"
#include "host/record/record_json.hpp"
#include "host/text/decimal.hpp"

namespace lazo {
namespace board {

namespace {

std::string decimals(uint32_t value, int places) {
  uint32_t scale = 1;
  for (int i = 0; i < places; ++i) scale *= 10;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%u.%0*u", value / scale, places, value % scale);
  return buf;
}

int32_t scaled(double v, double scale, int32_t lo, int32_t hi, const std::string& what) {
  const double s = std::round(v * scale);
  if (!std::isfinite(v) || s < lo || s > hi) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s %g is outside %g..%g (what the board's fixed point holds)",
                  what.c_str(), v, lo / scale, hi / scale);
    throw std::invalid_argument(buf);
  }
  return int32_t(s);
}

}  // namespace

double boardNumber(const BoardState& state, const std::string& tag, const std::string& key,
                   bool integer) {
  const std::string& text = state.at(tag, key);
  const std::optional<double> v = text::parseDecimal(text, false);
  const bool whole = v && *v >= 0 && *v <= 65535 && *v == std::floor(*v);
  if (!v || (integer && !whole)) {
    throw std::runtime_error("the board's #" + tag + " line says " + key + "=" + text + ", not " +
                             (integer ? "a whole number in 0..65535" : "a number") +
                             ": is it running the lazo firmware?");
  }
  return *v;
}

void reportedPi(int32_t gainTimes1e4, int32_t zeroTimes1e5, std::string& gain, std::string& zero) {
  int16_t g0 = 0, g1 = 0;
  core::piFromCommand(gainTimes1e4, zeroTimes1e5, g0, g1);
  gain = decimals(core::gainTimes1e4(g0), 4);
  zero = decimals((uint32_t(-g1) * 100000u + uint16_t(g0) / 2) / uint16_t(g0), 5);
}

/// The `k` command for K and z0 (refused beyond the board's fixed point), and what the board
/// will report for them; a note when the board's Q15 differs from the file's.
std::string piCommand(double k, double z, const std::optional<core::Settings>& file,
                      TuneResult& expected) {
  const int32_t k4 = scaled(k, 1e4, 1, core::kMaxGainTimes1e4, "tune: the gain K");
  const int32_t z5 = scaled(z, 1e5, 0, 100000, "tune: the zero z0");
  if (k4 * int64_t(z5) / 100000 > core::kMaxGainTimes1e4) {
    throw std::invalid_argument(
        "tune: K z0 is above 4.01 V/V (what the board's fixed point "
        "holds)");
  }
  reportedPi(k4, z5, expected.gain, expected.zero);
  if (file) {
    int16_t g0 = 0, g1 = 0;
    core::piFromCommand(k4, z5, g0, g1);
    if (g0 != file->controller.piG0Q15 || g1 != file->controller.piG1Q15) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the board holds the PI as Q15 %d, %d (the k command's 4 + 5 decimals); "
                    "the file has %d, %d",
                    g0, g1, file->controller.piG0Q15, file->controller.piG1Q15);
      expected.note = buf;
    }
  }
  return "k " + decimals(uint32_t(k4), 4) + " " + decimals(uint32_t(z5), 5);
}

std::vector<std::string> tuneCommands(const TuneRequest& request, const BoardState& before,
                                      TuneResult& expected) {
  std::optional<core::Settings> file;
  if (!request.settingsFile.empty()) {
    file = record::readSettingsFile(request.settingsFile, core::defaultSettings());
  }
  const bool boardSf =
      before.at("loop", "ctl") == record::controllerKindName(core::ControllerKind::kStateFeedback);
  // What to set: the file's record, the flags over it.
  std::optional<double> gain = request.gain, zero = request.zero;
  std::optional<core::AntiWindup> policy = request.antiWindup;
  std::optional<core::ControllerKind> kind = request.controller;
  // A record sends only the law it names: a state feedback's record carries the image's PI as
  // well, which would overwrite the one the board holds (a student's saved PI).
  const bool filePi = file && file->controller.kind == core::ControllerKind::kPi;
  if (file) {
    if (filePi && !gain) gain = record::gainOf(file->controller);
    if (filePi && !zero) zero = record::zeroOf(file->controller);
    if (filePi && !policy) policy = file->controller.antiWindup;
    if (!kind) kind = file->controller.kind;
  }
  // The half period: the flag's, else the file's when the board runs another (a board that does
  // not report one runs the seed's 6 s).
  std::optional<uint16_t> half;
  if (request.halfPeriod) {
    half = record::halfPeriodSamples(*request.halfPeriod, "tune: --half-period");
  }
  const std::string boardHalf = before.has("sq", "half")
                                    ? before.at("sq", "half")
                                    : decimals(core::kSquareHalfPeriodSamples, 1);
  if (!half && file && decimals(file->squareHalfPeriodSamples, 1) != boardHalf) {
    half = file->squareHalfPeriodSamples;
  }
  if (!gain && !zero && !policy && !kind && !half) {
    throw std::invalid_argument(
        "tune: nothing to send: give --gain, --zero, --anti-windup, "
        "--controller, --half-period or --settings");
  }
  std::vector<std::string> out;
  // K and z0 go together (one alone keeps the board's other); the board's words checked first.
  const double boardGain = boardNumber(before, "pi", "k");
  const double boardZero = boardNumber(before, "pi", "z");
  boardNumber(before, "sf", "crc", true);
  expected.gain = before.at("pi", "k");
  expected.zero = before.at("pi", "z");
  if (gain || zero) {
    out.push_back(piCommand(gain ? *gain : boardGain, zero ? *zero : boardZero, file, expected));
  }
  expected.antiWindup = policy ? record::antiWindupName(*policy) : before.at("pi", "aw");
  if (policy) out.push_back("aw " + expected.antiWindup);
  // The state feedback's constants change only while the PI runs.
  const bool wantSf = kind ? *kind == core::ControllerKind::kStateFeedback : boardSf;
  expected.controller = record::controllerKindName(wantSf ? core::ControllerKind::kStateFeedback
                                                          : core::ControllerKind::kPi);
  expected.stateFeedbackCrc = before.at("sf", "crc");
  if (file && wantSf) {
    if (boardSf) out.push_back("ctl pi");
    const auto* q = reinterpret_cast<const int16_t*>(&file->controller.stateFeedback);
    const size_t n = sizeof file->controller.stateFeedback / sizeof(int16_t);
    for (size_t i = 0; i < n; ++i)
      out.push_back("sf " + std::to_string(i) + " " + std::to_string(q[i]));
    expected.stateFeedbackCrc = std::to_string(
        core::crc16(&file->controller.stateFeedback, sizeof file->controller.stateFeedback));
    out.push_back("ctl state-feedback");
  } else if (kind && wantSf != boardSf) {
    out.push_back("ctl " + expected.controller);
  }
  if (half) {
    expected.halfPeriod = decimals(*half, 1);  // samples are tenths of a second
    out.push_back("half " + expected.halfPeriod);
  }
  if (file && !filePi && !gain && !zero && !policy) {
    expected.left = "the board's PI (K = " + expected.gain + ", z0 = " + expected.zero +
                    ", anti-windup " + expected.antiWindup + "): " + request.settingsFile +
                    " names the state feedback";
  } else if (filePi && !wantSf) {
    expected.left = "the board's state-feedback constants (CRC " + expected.stateFeedbackCrc +
                    "): " + request.settingsFile + " names the PI";
  }
  return out;
}

TuneResult runTune(BenchLink& link, const TuneRequest& request) {
  TuneResult result;
  link.waitForBoard();
  result.before = link.state();
  const std::vector<std::string> lines = tuneCommands(request, result.before, result);
  try {
    for (const auto& line : lines) result.steps.push_back({line, link.command(line)});
    result.after = link.state();
  } catch (const std::exception& e) {
    // Cut off part way (the board went away, a reply timed out): say what it had taken, so that
    // nobody assumes either the old settings or the new.
    std::string taken;
    for (const auto& step : result.steps) taken += (taken.empty() ? "" : ", ") + step.sent;
    throw std::runtime_error(std::string(e.what()) + "; the board had acknowledged " +
                             std::to_string(result.steps.size()) + " of " +
                             std::to_string(lines.size()) + " commands" +
                             (taken.empty() ? "" : " (" + taken + ")") +
                             " and saved nothing: it may run a mix of the old and new settings");
  }
  const auto check = [&](const std::string& tag, const std::string& key, const std::string& want) {
    const std::string& got = result.after.at(tag, key);
    if (got != want) {
      throw std::runtime_error("the board reports " + key + "=" + got + " in its #" + tag +
                               " line after tuning, not the " + want + " sent");
    }
  };
  check("pi", "k", result.gain);
  check("pi", "z", result.zero);
  check("pi", "aw", result.antiWindup);
  check("loop", "ctl", result.controller);
  check("sf", "crc", result.stateFeedbackCrc);
  if (!result.halfPeriod.empty()) check("sq", "half", result.halfPeriod);
  if (request.save) {
    const std::string reply = link.command("save");
    if (reply.rfind("#ok save", 0) != 0) {
      throw std::runtime_error("'save' was answered with '" + reply + "', not '#ok save ...'");
    }
    result.saveReply = reply;
    result.steps.push_back({"save", reply});
  }
  return result;
}

}  // namespace board
}  // namespace lazo
