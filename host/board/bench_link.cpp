#include "host/board/bench_link.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "firmware/core/command.hpp"
#include "firmware/core/image_descriptor.hpp"
#include "firmware/core/reply_tags.hpp"
#include "firmware/core/state_feedback.hpp"
#include "host/record/record_json.hpp"
#include "host/text/join.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace board {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

const std::string kFirmwareVersion =
    std::to_string(core::kFirmwareVersionMajor) + "." + std::to_string(core::kFirmwareVersionMinor);

// The openings of the board's replies (firmware/core/reply_tags.hpp).
const std::string kOk = LAZO_REPLY_OK " ", kErr = LAZO_REPLY_ERR " ", kBusy = kErr + "busy ",
                  kBootReply = "#" LAZO_TAG_BOOT " ";

bool allDigits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

}  // namespace

std::string explainRefusal(const std::string& reply) {
  if (reply.rfind(kErr, 0) != 0) return "";
  const std::string rest = reply.substr(kErr.size());
  const size_t space = rest.find(' ');
  const std::string error = rest.substr(0, space);
  const std::string command = space == std::string::npos ? "" : rest.substr(space + 1);
  char gain[16];
  std::snprintf(gain, sizeof gain, "%d.%04d", int(core::kMaxGainTimes1e4 / 10000),
                int(core::kMaxGainTimes1e4 % 10000));
  // The words from the firmware's tables (firmware/core/names.hpp, command.hpp).
  using text::joined;
  std::vector<std::string> sources = record::namesOf(core::kReferenceSourceNames);
  sources.erase(std::remove(sources.begin(), sources.end(), "fixed"), sources.end());  // volts
  const std::map<std::string, std::string> usage = {
      {"k", "k K z0, K 0.0001.." + std::string(gain) +
                " V/V (4 decimals), z0 0..1 (5 decimals), e.g. k 1.5996 "
                "0.95943"},
      {"aw", "aw " + joined(record::namesOf(core::kAntiWindupNames), " | ")},
      {"ctl", "ctl " + joined(record::namesOf(core::kControllerKindNames), " | ")},
      {"sf", "sf i q, i 0.." + std::to_string(sizeof(core::StateFeedbackConstants) / 2 - 1) +
                 ", q -32768..32767"},
      {"ref",
       "ref " + joined(sources, " | ") + ", or a fixed value 0..5 V (2 decimals), e.g. ref 2.5"},
      {"u", "u V, 0..5 V (2 decimals), e.g. u 2.5"},
      {"half", "half S, the square wave's half period, " +
                   text::formatNumber(core::kSquareHalfPeriodMinSamples * board::kSamplePeriodS) +
                   ".." +
                   text::formatNumber(core::kSquareHalfPeriodMaxSamples * board::kSamplePeriodS) +
                   " s (1 decimal), e.g. half 6.0"},
      {"tm", "tm " + joined(record::namesOf(core::kTelemetryFormatNames), " | ")}};
  const auto it = usage.find(command);
  const std::string form =
      it != usage.end() ? it->second : (command.empty() ? "" : command + " takes no arguments");
  if (error == "unknown") {
    return "no such command (" + joined(record::namesOf(core::kCommandNames), " ") + ")";
  }
  if (error == "syntax") {
    return "not the command's form: " + form +
           " (one space between words, numbers with a decimal point)";
  }
  if (error == "range") return "a value out of range: " + form;
  if (error == "long") {
    return "longer than the " + std::to_string(core::kMaxCommandLine) + " bytes a command may have";
  }
  if (error == "busy") {
    if (allDigits(command)) {
      return "the board dropped " + command +
             " command line(s): no room for their answers (send each only after the answer to "
             "the one before)";
    }
    if (command == "sf")
      return "the state feedback runs: change its constants under the PI (ctl pi)";
    if (command == "?") return "the answer to the last '?' has not begun: ask once it has arrived";
    return "a save is still being written, or the last one was less than a second ago (one a "
           "second at most, for the EEPROM's sake): send it again in a moment";
  }
  if (error == "nodata") return "no valid settings saved in the EEPROM (save first)";
  return "";
}

bool replyAnswers(const std::string& command, const std::string& reply) {
  // The line each command is acknowledged with (firmware/core/application.cpp, execute()).
  static const std::map<std::string, std::string> kAckTag = {
      {"k", LAZO_TAG_PI},        {"aw", LAZO_TAG_PI},
      {"ctl", LAZO_TAG_LOOP},    {"sf", LAZO_TAG_STATE_FEEDBACK},
      {"ref", LAZO_TAG_REF},     {"half", LAZO_TAG_SQUARE},
      {"tm", LAZO_TAG_LINK},     {"u", LAZO_TAG_OUT},
      {"auto", LAZO_TAG_OUT},    {"save", LAZO_TAG_SAVED},
      {"load", LAZO_TAG_LOADED}, {"defaults", LAZO_TAG_DEFAULTS},
      {"clear", LAZO_TAG_FAULT}};
  const std::string word = command.substr(0, command.find(' '));
  const auto known = kAckTag.find(word);
  if (reply.rfind(kOk, 0) == 0) {
    const size_t end = reply.find(' ', kOk.size());
    return known != kAckTag.end() && reply.substr(kOk.size(), end - kOk.size()) == known->second;
  }
  if (reply.rfind(kErr, 0) == 0) {
    // "#err <error> <word>"; no word for an unknown command or an overlong line.
    const size_t space = reply.find(' ', kErr.size());
    const std::string named = space == std::string::npos ? "" : reply.substr(space + 1);
    if (named.empty()) return known == kAckTag.end() || command.size() > core::kMaxCommandLine;
    return named == word;
  }
  return false;
}

bool isStateTag(const std::string& tag) {
  for (const char* known : core::kStateTags) {
    if (tag == known) return true;
  }
  return false;
}

const std::string& BoardState::at(const std::string& tag, const std::string& key) const {
  const auto line = lines.find(tag);
  if (line != lines.end()) {
    const auto field = line->second.find(key);
    if (field != line->second.end()) return field->second;
  }
  throw std::runtime_error("the board's state has no " + key + "= in its #" + tag +
                           " line: is it running the lazo firmware?");
}

BenchLink::BenchLink(SerialPort& port, double timeout)
    : port_(port), timeout_(timeout), gate_(port.takeWaiting()) {
  if (!(timeout > 0)) throw std::invalid_argument("the answer timeout must be > 0 s");
}

std::vector<std::string> BenchLink::pump(int timeoutMs) {
  std::string bytes, why;
  std::vector<std::string> replies;
  const auto status = port_.read(bytes, timeoutMs, &why);
  if (status == SerialPort::Status::kVanished) {
    throw std::runtime_error("the port " + port_.path() + " went away (" + why + ")");
  }
  if (status == SerialPort::Status::kInterrupted) throw std::runtime_error("interrupted");
  for (char c : gate_.pass(bytes)) {
    const auto line = assembler_.feed(c, 0);
    if (!line) continue;
    std::string text = line->text;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    log_.push_back(std::to_string(samples_.size()) + "\t" + text);
    if (!text.empty() && text[0] == '#') {
      // In checked mode a reply carries a check: taken without it, refused when it fails.
      const auto verified = telemetry::verifyReply(text);
      if (!verified) {
        ++rejected_;
        continue;
      }
      text = verified->text;
      // A cold reset or `tm plain` starts the board's line numbers afresh.
      if (telemetry::restartsNumbering(text)) grid_.restart();
      if (text.rfind(kBootReply, 0) == 0) bootVersion_ = telemetry::replyFields(text)["v"];
      replies.push_back(text);
      replies_.push_back({text, double(samples_.size()) * kSamplePeriodS});
    } else if (auto record = telemetry::parseLine(text, nullptr, grid_.checked())) {
      // In checked mode a plain-looking line is a checked one cut short: refused above.
      record->sample = grid_.place(record->sequence);
      record->t = double(record->sample) * kSamplePeriodS;
      samples_.push_back(*record);
      if (onSample) onSample(samples_.back());
    } else {
      ++rejected_;
    }
  }
  return replies;
}

void BenchLink::send(const std::string& line) {
  if (!gate_.talked()) waitForBoard();  // nothing reaches a board still in its bootloader
  std::string why;
  if (!port_.write(line + "\n", 1000, &why)) {
    throw std::runtime_error("cannot send '" + line + "' to " + port_.path() + ": " + why);
  }
  log_.push_back(std::to_string(samples_.size()) + "\t> " + line);
}

void BenchLink::waitForBoard() {
  const auto start = Clock::now();
  while (!gate_.talked()) {
    if (since(start) > std::max(timeout_, 2.5)) {
      const std::string stale = gate_.dropped() > 0
                                    ? " (only the " + std::to_string(gate_.dropped()) +
                                          " bytes of an old line it held when it opened)"
                                    : "";
      throw std::runtime_error("the board on " + port_.path() + " sent nothing within " +
                               seconds(std::max(timeout_, 2.5)) + stale +
                               " (is it running the lazo firmware, at this baud rate?)");
    }
    pump(20);
  }
  drain();
}

void BenchLink::drain(double s) {
  const auto start = Clock::now();
  while (since(start) < s) pump(20);
}

std::string BenchLink::command(const std::string& line) {
  send(line);
  const auto start = Clock::now();
  uint64_t dropped = 0;  // "#err busy N": lines the board had no room for, ours perhaps
  while (since(start) < timeout_) {
    for (const auto& reply : pump(20)) {
      if (reply.rfind(kBusy, 0) == 0) {
        const std::string n = reply.substr(kBusy.size());
        if (allDigits(n) && n.size() <= 5) dropped += std::stoull(n);
      }
      if (!replyAnswers(line, reply)) continue;  // the state's lines, a late answer
      if (reply.rfind(LAZO_REPLY_OK, 0) == 0) return reply;
      if (reply.rfind(LAZO_REPLY_ERR, 0) == 0) {
        const std::string why = explainRefusal(reply);
        throw std::runtime_error("the board refused '" + line + "': " + reply +
                                 (why.empty() ? "" : " (" + why + ")"));
      }
    }
  }
  if (dropped > 0) {
    throw std::runtime_error("no answer to '" + line + "' from " + port_.path() + " within " +
                             seconds(timeout_) + ": the board dropped " + std::to_string(dropped) +
                             " command line(s) meanwhile for want of room (is another program "
                             "sending to it?)");
  }
  throw std::runtime_error("no answer to '" + line + "' from " + port_.path() + " within " +
                           seconds(timeout_) + " (is the board running the lazo firmware?)");
}

namespace {

void requireVersion(const std::string& version, const std::string& port) {
  if (version == kFirmwareVersion) return;
  throw std::runtime_error("the board on " + port + " runs lazo firmware v" + version +
                           ", this lazo talks to v" + kFirmwareVersion +
                           ": flash this build's image (lazo flash)");
}

}  // namespace

BoardState BenchLink::state() {
  send("?");
  // The boot line waited for: the state's lines are this build's firmware's only.
  if (!bootVersion_.empty()) requireVersion(bootVersion_, port_.path());
  BoardState state;
  const auto start = Clock::now();
  while (since(start) < timeout_) {
    for (const auto& reply : pump(20)) {
      if (reply.rfind(LAZO_REPLY_ERR, 0) == 0) {
        throw std::runtime_error("the board refused '?': " + reply);
      }
      auto fields = telemetry::replyFields(reply);
      if (fields.count("ok")) continue;  // a late acknowledgement
      const std::string tag = fields["tag"];
      // The state's lines are those of this build's firmware: an older image answers with
      // others, so say which it is instead of waiting for lines that never come.
      if (tag == LAZO_TAG_FW || tag == LAZO_TAG_BOOT) requireVersion(fields["v"], port_.path());
      if (isStateTag(tag)) state.lines[tag] = fields;
      if (tag == LAZO_TAG_STATE_FEEDBACK &&
          state.lines.size() == sizeof core::kStateTags / sizeof *core::kStateTags) {
        return state;
      }
    }
  }
  throw std::runtime_error("no complete state (answer to '?') from " + port_.path() + " within " +
                           seconds(timeout_) + " (is the board running the lazo firmware?)");
}

void BenchLink::collect(size_t samples) {
  const size_t target = samples_.size() + samples;
  auto start = Clock::now();
  size_t seen = samples_.size();
  while (samples_.size() < target) {
    pump(20);
    if (samples_.size() != seen) {
      seen = samples_.size();
      start = Clock::now();
    } else if (since(start) > timeout_) {
      throw std::runtime_error("no telemetry from " + port_.path() + " for " + seconds(timeout_));
    }
  }
}

CheckedTelemetry::CheckedTelemetry(BenchLink& link, const BoardState& state) : link_(link) {
  if (state.at(LAZO_TAG_LINK, "tm") == "plain") {
    link_.command("tm checked");
    switched_ = true;
  }
}

void CheckedTelemetry::restore() {
  if (!switched_) return;
  switched_ = false;
  link_.command("tm plain");
}

CheckedTelemetry::~CheckedTelemetry() {
  try {
    restore();
  } catch (const std::exception&) {
    // The first failure is the one the caller reports.
  }
}

}  // namespace board
}  // namespace lazo
