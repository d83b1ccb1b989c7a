#include "host/board/recorded_controller.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "firmware/core/command.hpp"
#include "firmware/core/crc16.hpp"
#include "host/record/record_json.hpp"
#include "host/text/decimal.hpp"
#include "host/text/join.hpp"

namespace lazo {
namespace board {

namespace {

constexpr const char* kHead = "controller ";

// A printed number that must be there and read ("k=abc" is not a PI).
double numberOf(const std::string& text, const std::string& what, const std::string& where) {
  const auto v = text::parseDecimal(text, false);
  if (!v) throw std::invalid_argument(where + ": the controller's " + what + " '" + text + "'");
  return *v;
}

}  // namespace

std::string RecordedController::text() const {
  return "ctl=" + law + " k=" + gain + " z=" + zero + " aw=" + policy +
         " sf_crc=" + stateFeedbackCrc;
}

std::vector<RecordedController> recordedControllers(
    const std::vector<telemetry::LineAssembler::Line>& replies) {
  std::vector<RecordedController> out;
  RecordedController now;
  for (const auto& reply : replies) {
    const auto fields = telemetry::replyFields(reply.text);
    const auto tag = fields.find("tag");
    if (tag == fields.end()) continue;
    const auto field = [&](const char* key) {
      const auto f = fields.find(key);
      return f == fields.end() ? std::string() : f->second;
    };
    if (tag->second == "boot") {
      now = RecordedController{};  // what it runs now is said again after the boot line
      continue;
    }
    if (tag->second == "loop" && !field("ctl").empty()) now.law = field("ctl");
    if (tag->second == "pi" && !field("k").empty()) {
      now.gain = field("k");
      now.zero = field("z");
      now.policy = field("aw");
    }
    if (tag->second == "sf" && !field("crc").empty()) now.stateFeedbackCrc = field("crc");
    if (now.law.empty() || now.gain.empty() || now.stateFeedbackCrc.empty()) continue;
    now.t = reply.t;
    if (out.empty() || !(out.back() == now)) out.push_back(now);
  }
  return out;
}

std::vector<std::string> controllerComments(const std::vector<RecordedController>& controllers) {
  std::vector<std::string> out;
  for (const auto& c : controllers) {
    char t[32];
    std::snprintf(t, sizeof t, "t=%.3f ", c.t);
    out.push_back(kHead + std::string(t) + c.text());
  }
  return out;
}

std::vector<RecordedController> controllersFromComments(const std::vector<std::string>& comments,
                                                        const std::string& path) {
  std::vector<RecordedController> out;
  for (const std::string& comment : comments) {
    size_t start = comment.find_first_not_of(" #");
    if (start == std::string::npos || comment.compare(start, 11, kHead) != 0) continue;
    std::istringstream words(comment.substr(start + 11));
    RecordedController c;
    std::string word, t;
    while (words >> word) {
      const size_t eq = word.find('=');
      const std::string key = word.substr(0, eq),
                        value = eq == word.npos ? "" : word.substr(eq + 1);
      if (key == "t") t = value;
      if (key == "ctl") c.law = value;
      if (key == "k") c.gain = value;
      if (key == "z") c.zero = value;
      if (key == "aw") c.policy = value;
      if (key == "sf_crc") c.stateFeedbackCrc = value;
    }
    const std::string where = path + ": '#" + comment + "'";
    c.t = numberOf(t, "time t", where);
    try {
      record::controllerKindFromName(c.law);
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument(where + ": the law ctl='" + c.law + "' is not " +
                                  text::joined(record::controllerKindNames(), " or "));
    }
    out.push_back(c);
  }
  return out;
}

nlohmann::json controllersToJson(const std::vector<RecordedController>& controllers) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : controllers) {
    const auto number = [](const std::string& s) {
      const auto v = text::parseDecimal(s, false);
      return v ? nlohmann::json(*v) : nlohmann::json(s);
    };
    out.push_back({{"t", c.t},
                   {"law", c.law},
                   {"gain", number(c.gain)},
                   {"zero", number(c.zero)},
                   {"anti_windup", c.policy},
                   {"state_feedback_crc", number(c.stateFeedbackCrc)}});
  }
  return out;
}

core::Settings settingsOf(const RecordedController& c, const core::Settings& image) {
  const std::string where = "the recording's controller (" + c.text() + ")";
  core::Settings s = image;
  // The printed K (4 decimals) and z0 (5) are what the `k` command takes: the board's own Q15.
  const double k4 = std::round(numberOf(c.gain, "K", where) * 1e4);
  const double z5 = std::round(numberOf(c.zero, "z0", where) * 1e5);
  if (!(k4 >= 1 && k4 <= core::kMaxGainTimes1e4 && z5 >= 0 && z5 <= 100000)) {
    throw std::invalid_argument(where + ": K or z0 outside what the board's fixed point holds");
  }
  core::piFromCommand(int32_t(k4), int32_t(z5), s.controller.piG0Q15, s.controller.piG1Q15);
  s.controller.antiWindup = record::antiWindupFromName(c.policy);
  s.controller.kind = record::controllerKindFromName(c.law);
  if (s.controller.kind == core::ControllerKind::kStateFeedback) {
    const auto& sf = image.controller.stateFeedback;
    const std::string imageCrc = std::to_string(core::crc16(&sf, sizeof sf));
    if (c.stateFeedbackCrc != imageCrc) {
      throw std::invalid_argument(
          where + ": its state feedback is not the image's (constants CRC " + imageCrc +
          "), and the board reports only the CRC: give the record it was tuned with, "
          "--settings FILE");
    }
  }
  return s;
}

std::optional<core::Settings> recordedSettings(const std::vector<std::string>& comments,
                                               const std::string& path, const core::Settings& image,
                                               std::string& note) {
  const auto controllers = controllersFromComments(comments, path);
  if (controllers.empty()) return std::nullopt;
  const core::Settings s = settingsOf(controllers.front(), image);
  note = "the controller simulated is the one the board said it ran (the log's header), " +
         record::describe(s.controller);
  if (controllers.size() > 1) {
    char t[32];
    std::snprintf(t, sizeof t, "%.1f", controllers[1].t);
    note += "; the board changed it at t = " + std::string(t) + " s (" + controllers[1].text() +
            "), which the simulation does not";
  }
  return s;
}

}  // namespace board
}  // namespace lazo
