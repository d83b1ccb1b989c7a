#include "host/dashboard/session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "firmware/core/command.hpp"
#include "host/board/bench_link.hpp"
#include "host/board/recorded_controller.hpp"
#include "host/control/time_optimal.hpp"
#include "host/telemetry/csv.hpp"

namespace lazo {
namespace dashboard {

namespace {

constexpr size_t kMaxEvents = 20000;  // events kept for streams that lag behind
constexpr size_t kRecentReplies = 60;
constexpr size_t kSnapshotCommands = 60;
constexpr size_t kMaxQueued = 8;  // commands waiting to be sent
constexpr size_t kMaxStatusMarks = 200;
constexpr double kTimeStep = 1e-6;  // s between records that arrived in one chunk

// Text that may hold bytes off the line (noise): never let them break the JSON.
std::string dumped(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool startsWith(const std::string& s, const std::string& head) {
  return s.compare(0, head.size(), head) == 0;
}

// Whether a command leaves the loop as it was: the state, the telemetry format, a save. The page
// marks only the others on its plot (commandJson's "changes_loop"); edges are judged by them.
bool changesLoop(const std::string& command) {
  return !(command == "?" || startsWith(command, "tm ") || command == "save");
}

// The board's own lines: its start and its state.
bool isBoardTag(const std::string& tag) {
  return tag == "boot" || board::isStateTag(tag);
}

}  // namespace

Session::Session(SessionConfig config) : config_(std::move(config)) {
  csvWritten_ = std::chrono::steady_clock::now();
}

void Session::publish(const std::string& name, const nlohmann::json& data) {
  events_.push_back({nextSeq_++, "event: " + name + "\ndata: " + dumped(data) + "\n\n"});
  while (events_.size() > kMaxEvents) events_.pop_front();
  eventsChanged_.notify_all();
}

nlohmann::json Session::commandJson(const CommandRecord& c) const {
  return {{"id", c.id},
          {"text", c.text},
          {"origin", c.origin},
          {"state", c.state},
          {"reply", c.reply},
          {"explanation", c.explanation},
          {"changes_loop", changesLoop(c.text)},
          {"t_sent", c.tSent},
          {"t_reply", c.tReply < 0 ? nlohmann::json(nullptr) : nlohmann::json(c.tReply)}};
}

void Session::publishCommand(const CommandRecord& c) {
  publish("command", commandJson(c));
}

void Session::publishStatus() {
  if (config_.log) config_.log(statusState_ + ": " + statusText_);
  publish("status",
          {{"state", statusState_}, {"text", statusText_}, {"connections", connections_}});
}

void Session::loseWaiting() {
  for (const auto* ids : {&pending_, &queued_}) {
    for (uint64_t id : *ids) {
      CommandRecord& c = commands_[id - 1];
      c.state = "lost";
      c.explanation = "the board went away before it answered";
      publishCommand(c);
    }
  }
  pending_.clear();
  queued_.clear();
}

void Session::connected(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  loseWaiting();  // nothing of the last connection is answered on this one
  if (auto partial = assembler_.flush()) telemetry_.addUnterminated(*partial);
  connected_ = true;
  stateAsked_ = false;
  formatDecided_ = false;
  switchedToChecked_ = false;
  ++connections_;
  connectionStarts_.push_back(telemetry_.records.size());
  run_.clear();
  edgeStart_ = 0;
  statusState_ = "connected";
  statusText_ = what;
  publishStatus();
}

void Session::disconnected(const std::string& why, bool waiting) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string state = waiting && !connected_ && connections_ == 0 ? "waiting" : "lost";
  if (!connected_ && statusState_ == state && statusText_ == why) return;  // no news
  const bool wasConnected = connected_;
  if (connected_) endRun();
  connected_ = false;
  if (auto partial = assembler_.flush()) telemetry_.addUnterminated(*partial);
  loseWaiting();
  outgoing_.clear();
  haveOutgoing_ = false;
  statusState_ = state;
  statusText_ = why;
  if (wasConnected) markStatus("lost", lastByteT_);  // once, where the board went away
  publishStatus();
}

void Session::feed(char byte, double t) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopped_) return;
  lastByteT_ = t;
  if (auto line = assembler_.feed(byte, t)) addLine(*line);
}

void Session::addLine(const telemetry::LineAssembler::Line& line) {
  const size_t records = telemetry_.records.size();
  const size_t replies = telemetry_.replies.size();
  telemetry_.add(line);
  if (telemetry_.records.size() > records) {
    telemetry::Record& r = telemetry_.records.back();
    if (records > 0 && r.t <= telemetry_.records[records - 1].t) {
      r.t = telemetry_.records[records - 1].t + kTimeStep;
    }
    addRecord(r);
  } else if (telemetry_.replies.size() > replies) {
    addReply(telemetry_.replies.back());  // without its check
  } else {
    publish("reject", {{"t", line.t}, {"text", line.text}, {"count", telemetry_.rejected.size()}});
  }
}

void Session::addRecord(telemetry::Record record) {
  // The edge that ended at the last sample, now that the reply to a command that ended it (sent
  // after that sample's line) is in.
  if (edgeToReport_) {
    reportEdge(*edgeToReport_, true);
    edgeToReport_.reset();
  }
  run_.push_back(record);
  const size_t i = run_.size() - 1;
  // The first sample of a connection after the first: the page breaks its lines there.
  const bool resumed = i == 0 && connections_ > 1;
  if (resumed) markStatus("connected", record.t);
  publish("sample", {{"t", record.t},
                     {"r", record.r},
                     {"y", record.y},
                     {"u", record.u},
                     {"n", telemetry_.records.size()},
                     {"gap", resumed}});
  if (i > 0 && std::fabs(run_[i].r - run_[i - 1].r) >= config_.edgeThreshold) {
    // The edge that began at edgeStart_ is complete: the engine's over the run up to the first
    // record of the next one, so that it is not taken for the run's last.
    const std::vector<telemetry::Record> upTo(run_.begin(), run_.begin() + long(i) + 1);
    for (const sim::Edge& e : sim::findEdges(upTo, config_.edgeThreshold)) {
      if (e.first == edgeStart_) edgeToReport_ = e;
    }
    edgeStart_ = i;
  }
  // Once the board talks, ask for its state (a UNO that resets when the port opens misses
  // what is sent during its bootloader's second).
  if (!formatDecided_) {
    formatDecided_ = true;
    if (config_.checkedTelemetry && record.sequence < 0) {
      switchedToChecked_ = submitLocked("tm checked", "dashboard").accepted;
    }
  }
  if (!stateAsked_ && config_.noBenchLink.empty()) {
    stateAsked_ = true;
    submitLocked("?", "dashboard");
  }
}

bool Session::restorePlain() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!switchedToChecked_ || !connected_) return false;
  switchedToChecked_ = false;
  return submitLocked("tm plain", "dashboard").accepted;
}

void Session::endRun() {
  if (edgeToReport_) {
    reportEdge(*edgeToReport_, true);
    edgeToReport_.reset();
  }
  if (!run_.empty() && edgeStart_ < run_.size()) {
    for (const sim::Edge& e : sim::findEdges(run_, config_.edgeThreshold)) {
      if (e.first == edgeStart_) reportEdge(e, false);
    }
  }
  run_.clear();
  edgeStart_ = 0;
}

nlohmann::json Session::boundFor(const sim::Edge& edge) {
  if (!config_.plant) {
    return {{"bound", nullptr}, {"bound_note", "plant unknown (give --r1 --r2 --c1 --c2)"}};
  }
  const std::pair<long, long> key{std::lround(edge.from * 100), std::lround(edge.to * 100)};
  auto it = bounds_.find(key);
  if (it == bounds_.end()) {
    nlohmann::json b;
    try {
      const auto result = control::minimumSettlingTime(config_.plant->model(), edge.from, edge.to);
      b = {{"bound", result.settlingTime},
           {"bound_note", "time-optimal, from rest at the edge's start, inputs 0..5 V"}};
    } catch (const std::exception& e) {
      b = {{"bound", nullptr}, {"bound_note", std::string("no bound: ") + e.what()}};
    }
    it = bounds_.emplace(key, b).first;
  }
  return it->second;
}

std::string Session::edgeDisturbance(const sim::Edge& edge) const {
  // A command's reply leaves after the telemetry line of the period it ran in, or of the next
  // one: a reply within a sample of the edge's first sample started it; within a sample of the
  // next edge's first, it ended this one; between, it changed the loop during it.
  const double ts = board::kSamplePeriodS, t1 = edge.t, t2 = edge.tLast + ts;
  std::string during, ended;
  char buf[96];
  for (const CommandRecord& c : commands_) {
    if (c.state != "ok" || !changesLoop(c.text)) continue;
    std::snprintf(buf, sizeof buf, "'%s' at t = %.2f s", c.text.c_str(), c.tReply);
    if (c.tReply > t1 + ts && c.tReply <= t2 - ts) {
      during += (during.empty() ? "" : ", ") + std::string(buf);
    } else if (c.tReply > t2 - ts && c.tReply <= t2 + ts) {
      ended = buf;
    }
  }
  if (!during.empty()) return during + " during the edge: not the controller's own";
  for (const auto& m : disturbanceMarks_) {
    const double t = m["t"].get<double>();
    if (t > t1 && t <= t2) return m["label"].get<std::string>() + " during the edge";
  }
  // Ended by a command: a measurement only when the output had held the band (the engine's rule).
  if (!ended.empty() && !analysis::heldBand(edge, t2)) {
    return "ended by " + ended + " before it held the band for 1 s";
  }
  return "";
}

void Session::reportEdge(const sim::Edge& edge, bool complete) {
  nlohmann::json j = sim::edgeToJson(edge, false);
  j.erase("seed");
  j["t_last"] = edge.tLast;
  j["complete"] = complete;
  j["index"] = edges_.size();
  j["connection"] = connections_;
  const nlohmann::json b = boundFor(edge);
  j["bound"] = b["bound"];
  j["bound_note"] = b["bound_note"];
  j["ratio"] = nullptr;
  const std::string disturbed = edgeDisturbance(edge);
  j["disturbed"] = disturbed.empty() ? nlohmann::json(nullptr) : nlohmann::json(disturbed);
  if (disturbed.empty() && edge.measured() && edge.metrics.settlingTime && b["bound"].is_number() &&
      b["bound"].get<double>() > 0) {
    j["ratio"] = *edge.metrics.settlingTime / b["bound"].get<double>();
  }
  edges_.push_back(j);
  publish("edge", j);
}

void Session::addReply(const telemetry::LineAssembler::Line& line) {
  const auto fields = telemetry::replyFields(line.text);
  nlohmann::json f = nlohmann::json::object();
  for (const auto& [k, v] : fields) f[k] = v;
  const nlohmann::json reply = {{"t", line.t}, {"text", line.text}, {"fields", f}};
  recentReplies_.push_back(reply);
  while (recentReplies_.size() > kRecentReplies) recentReplies_.pop_front();
  publish("reply", reply);

  const std::string tag = fields.count("tag") ? fields.at("tag") : "";
  // After a reset the state is asked again at the next line (recorded_controller.hpp).
  if (tag == "boot") stateAsked_ = false;
  if (isBoardTag(tag)) {
    nlohmann::json values = f;
    values.erase("tag");
    values.erase("ok");
    values["t"] = line.t;
    // The answer to "?" opens with "#fw", a start with "#boot": the same fields, one entry.
    board_[tag == "fw" ? "boot" : tag] = values;
    publish("board", board_);
  }
  const bool ack = startsWith(line.text, "#ok ") || startsWith(line.text, "#err ");
  // "?" has no acknowledgement: the state lines are its answer, the last one "#sf" (a "#fault"
  // line may follow).
  const bool stateEnd = tag == "sf" && !fields.count("ok");
  for (auto it = pending_.begin(); (ack || stateEnd) && it != pending_.end(); ++it) {
    CommandRecord& c = commands_[*it - 1];
    if ((c.text == "?") != stateEnd) continue;
    if (!stateEnd && !board::replyAnswers(c.text, line.text)) continue;  // a late answer
    c.state = stateEnd ? "ok" : (startsWith(line.text, "#ok ") ? "ok" : "err");
    c.reply = stateEnd ? "state lines #fw .. #sf" : line.text;
    c.explanation = board::explainRefusal(line.text);
    c.tReply = line.t;
    pending_.erase(it);
    publishCommand(c);
    break;
  }
  sendNextLocked();
  // Settings replaced whole, or saved: ask for the state, so that the page shows what the board
  // now runs and holds.
  if (line.text == "#ok defaults" || startsWith(line.text, "#ok load ") ||
      startsWith(line.text, "#ok save ")) {
    submitLocked("?", "dashboard");
  }
}

Session::Submitted Session::submit(const std::string& line, const std::string& origin) {
  std::lock_guard<std::mutex> lock(mutex_);
  return submitLocked(line, origin);
}

Session::Submitted Session::submitLocked(const std::string& line, const std::string& origin) {
  Submitted s;
  if (stopped_) {
    s.error = "the dashboard is stopping";
    return s;
  }
  if (line.find_first_not_of(' ') == std::string::npos) {
    s.error = "empty command";
    s.invalid = true;
    return s;
  }
  if (line.size() > core::kMaxCommandLine) {
    s.error =
        "longer than the " + std::to_string(core::kMaxCommandLine) + " bytes a command may have";
    s.invalid = true;
    return s;
  }
  for (unsigned char c : line) {
    if (c < 0x20 || c > 0x7e) {
      s.error = "not printable ASCII (one command per line)";
      s.invalid = true;
      return s;
    }
  }
  if (!config_.noBenchLink.empty()) {
    s.error = config_.noBenchLink;
    return s;
  }
  if (!connected_) {
    s.error = "no board connected (" + statusText_ + ")";
    return s;
  }
  if (queued_.size() >= kMaxQueued) {
    s.error = "busy: " + std::to_string(queued_.size()) +
              " commands queued behind the one the board is answering; send this one later";
    return s;
  }
  CommandRecord c;
  c.id = commands_.size() + 1;
  c.text = line;
  c.origin = origin;
  c.state = "queued";
  c.tSent = lastByteT_;
  commands_.push_back(c);
  queued_.push_back(c.id);
  publishCommand(c);
  sendNextLocked();
  s.accepted = true;
  s.id = c.id;
  return s;
}

void Session::sendNextLocked() {
  if (!pending_.empty() || queued_.empty() || !connected_) return;
  CommandRecord& c = commands_[queued_.front() - 1];
  queued_.pop_front();
  c.state = "sent";
  c.tSent = lastByteT_;
  c.hostSent = std::chrono::steady_clock::now();
  outgoing_.insert(outgoing_.end(), c.text.begin(), c.text.end());
  outgoing_.push_back('\n');
  haveOutgoing_ = true;
  pending_.push_back(c.id);
  publishCommand(c);
}

void Session::markDisturbance(double t, const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  const nlohmann::json mark = {{"t", t}, {"label", label}};
  disturbanceMarks_.push_back(mark);
  if (disturbanceMarks_.size() > kMaxStatusMarks)
    disturbanceMarks_.erase(disturbanceMarks_.begin());
  publish("disturbance", mark);
}

void Session::markStatus(const std::string& state, double t) {
  statusMarks_.push_back({{"t", t}, {"state", state}});
  if (statusMarks_.size() > kMaxStatusMarks) statusMarks_.erase(statusMarks_.begin());
}

bool Session::nextByte(char& c) {
  if (!haveOutgoing_) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  if (outgoing_.empty()) return false;
  c = outgoing_.front();
  outgoing_.pop_front();
  haveOutgoing_ = !outgoing_.empty();
  return true;
}

std::string Session::takeBytes() {
  if (!haveOutgoing_) return {};
  std::lock_guard<std::mutex> lock(mutex_);
  std::string bytes(outgoing_.begin(), outgoing_.end());
  outgoing_.clear();
  haveOutgoing_ = false;
  return bytes;
}

std::string Session::snapshot(uint64_t& cursor) const {
  std::lock_guard<std::mutex> lock(mutex_);
  cursor = nextSeq_ - 1;
  nlohmann::json samples = nlohmann::json::array();
  const auto& records = telemetry_.records;
  const double keep = std::max(config_.windowSeconds, 120.0);
  size_t first = records.size();
  while (first > 0 && records[first - 1].t >= records.back().t - keep) --first;
  for (size_t i = first; i < records.size(); ++i) {
    const bool gap = connectionStarts_.size() > 1 && i != connectionStarts_.front() &&
                     std::binary_search(connectionStarts_.begin(), connectionStarts_.end(), i);
    samples.push_back({{"t", records[i].t},
                       {"r", records[i].r},
                       {"y", records[i].y},
                       {"u", records[i].u},
                       {"n", i + 1},
                       {"gap", gap}});
  }
  nlohmann::json commands = nlohmann::json::array();
  for (size_t i = commands_.size() > kSnapshotCommands ? commands_.size() - kSnapshotCommands : 0;
       i < commands_.size(); ++i) {
    commands.push_back(commandJson(commands_[i]));
  }
  nlohmann::json plant = nullptr;
  if (config_.plant) {
    plant = {{"r1", config_.plant->r1},
             {"r2", config_.plant->r2},
             {"c1", config_.plant->c1},
             {"c2", config_.plant->c2}};
  }
  const nlohmann::json j = {
      {"config",
       {{"source", config_.source},
        {"window", config_.windowSeconds},
        {"pace", config_.pace},
        {"csv", config_.csvPath},
        {"edge_threshold", config_.edgeThreshold},
        {"no_bench_link", config_.noBenchLink},
        {"plant", plant}}},
      {"samples", samples},
      {"sample_count", records.size()},
      {"rejected", telemetry_.rejected.size()},
      {"edges", edges_},
      {"commands", commands},
      {"board", board_},
      {"controllers", board::controllersToJson(board::recordedControllers(telemetry_.replies))},
      {"status_marks", statusMarks_},
      {"disturbance_marks", disturbanceMarks_},
      {"replies",
       nlohmann::json(std::vector<nlohmann::json>(recentReplies_.begin(), recentReplies_.end()))},
      {"status", {{"state", statusState_}, {"text", statusText_}, {"connections", connections_}}}};
  return dumped(j);
}

bool Session::waitEvents(uint64_t& cursor, std::string& sse, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  eventsChanged_.wait_for(
      lock, timeout, [&] { return stopped_ || (!events_.empty() && events_.back().seq > cursor); });
  if (events_.empty() || events_.back().seq <= cursor) return false;
  // A stream that fell more than kMaxEvents behind skips what is gone.
  for (auto it = events_.begin(); it != events_.end(); ++it) {
    if (it->seq <= cursor) continue;
    sse += it->text;
  }
  cursor = events_.back().seq;
  return true;
}

void Session::housekeeping() {
  bool due = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    for (auto it = pending_.begin(); it != pending_.end();) {
      CommandRecord& c = commands_[*it - 1];
      if (std::chrono::duration<double>(now - c.hostSent).count() > config_.replyTimeout) {
        c.state = "timeout";
        char why[96];
        std::snprintf(why, sizeof why, "no reply within %g s (the board may still run it)",
                      config_.replyTimeout);
        c.explanation = why;
        publishCommand(c);
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
    sendNextLocked();
    due = telemetry_.records.size() != csvRows_ &&
          std::chrono::duration<double>(now - csvWritten_).count() >= config_.csvEvery;
  }
  if (due) writeCsv();
}

void Session::writeCsv() {
  std::vector<telemetry::Record> records;
  std::vector<std::string> comments;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    records = telemetry_.records;
    comments = board::controllerComments(board::recordedControllers(telemetry_.replies));
    csvRows_ = records.size();
    csvWritten_ = std::chrono::steady_clock::now();
  }
  const auto parent = std::filesystem::path(config_.csvPath).parent_path();
  std::error_code ignored;
  if (!parent.empty()) std::filesystem::create_directories(parent, ignored);
  // A board's log also places each line on its sample grid (k): its t is the host's clock.
  telemetry::Table table = telemetry::recordsToTable(records, config_.pace == 0);
  table.comments = comments;  // the controller the board ran, for `lazo compare`
  telemetry::writeCsv(config_.csvPath, table, 10);
}

void Session::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stopped_) {
      if (connected_) endRun();
      connected_ = false;
      statusState_ = "stopped";
      statusText_ = "the dashboard ended; recording in " + config_.csvPath;
      publishStatus();
      stopped_ = true;
    }
    eventsChanged_.notify_all();
  }
  writeCsv();
}

size_t Session::samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return telemetry_.records.size();
}

double Session::lastTime() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lastByteT_;
}

uint64_t Session::connections() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return connections_;
}

}  // namespace dashboard
}  // namespace lazo
