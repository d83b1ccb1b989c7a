#pragma once
/// `lazo dashboard`'s hub: what the board sends (bytes, decoded by the one telemetry decoder),
/// what the page asks (command lines of the bench link), and what the page is told (events).
///
/// Threads: one link thread (the simulated UNO or a serial port) calls connected(), feed(),
/// disconnected() and takes the bytes for the board; the web server's threads call submit(),
/// snapshot() and waitEvents(); the main thread calls housekeeping() and finish().
///
/// Time: session seconds. For the simulated UNO, the simulated time of each byte (plus the end
/// of the previous runs, when the simulator restarted); for a port, host time since the start.
/// Records get strictly increasing times (lines read in one chunk are spaced by 1 us), so the
/// CSV is a valid t,r,y,u file.
///
/// Events (Server-Sent Events, one JSON object each):
///   sample   {t, r, y, u, n, gap}     a telemetry line (n: samples recorded so far; gap: the
///                                     first of a connection after the first)
///   reply    {t, text, fields}        a '#' line from the board, with its key=value words
///   board    {pi:{...}, loop:{...}, ref:{...}, cnt:{...}, ee:{...}, boot:{...}}
///                                     the controller and its state, from the reply lines
///   command  {id, text, state, reply, explanation, changes_loop, t_sent, t_reply, origin}
///                                     state: queued | sent | ok | err | timeout | lost
///   edge     sim::edgeToJson + {complete, bound, bound_note, ratio, disturbed}
///   status   {state, text, connections}  state: waiting | connected | lost | stopped
///   hello    the snapshot a new client starts from (config, recent samples, edges, commands,
///            board, status, status_marks, recent replies)
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/reference.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/sim/edge_report.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace dashboard {

struct SessionConfig {
  std::string csvPath = "out/dashboard.csv";
  std::string source;  ///< shown on the page: "simulated UNO (...)" or "port /dev/ttyACM0"
  /// The plant, when known: each edge then gets the time-optimal bound (host/control).
  std::optional<plant::RcLadder> plant;
  double windowSeconds = 60;  ///< the page's rolling window, s
  double pace = 0;            ///< simulated seconds per wall second (simulator only; 0: a port)
  double edgeThreshold = core::kEdgeStepVolts;  ///< V: a reference change this large starts an edge
  double replyTimeout = 3;  ///< host s: a command without reply by then is marked "timeout"
  double csvEvery = 2;      ///< host s between atomic rewrites of the CSV while running
  /// A board that sends plain lines is switched to checked ones on each connection's first line
  /// (`tm checked`: dropped and corrupted lines counted) and back at the end (restorePlain()).
  /// `lazo dashboard --port` does (not --sim: the simulator's bytes cannot be lost).
  bool checkedTelemetry = false;
  /// Non-empty: the board does not speak the bench link (a foreign image, no lazo descriptor):
  /// why. No command is sent to it (not even "?" at connect), and the page says so.
  std::string noBenchLink;
  /// Told every change of the connection ("connected: ...", "lost: ..."), e.g. for stderr.
  std::function<void(const std::string&)> log;
};

/// A command sent to the board and what became of it.
struct CommandRecord {
  uint64_t id = 0;
  std::string text;         ///< the line without its "\n"
  std::string origin;       ///< "page" or "dashboard" (the "?" sent at connect)
  std::string state;        ///< queued | sent | ok | err | timeout | lost
  std::string reply;        ///< the board's acknowledgement ("#ok ...", "#err ...")
  std::string explanation;  ///< what a refusal means (board::explainRefusal), or why no reply
  double tSent = 0;         ///< session s: the last byte received before it was queued
  double tReply = -1;       ///< session s: the reply line's time
  std::chrono::steady_clock::time_point hostSent;
};

class Session {
 public:
  explicit Session(SessionConfig config);

  // The link thread.
  /// A board (re)connected: a new run of edges starts; `what` names it for the page.
  void connected(const std::string& what);
  /// The board went away (port unplugged, simulator ended); `waiting`: not (yet) reachable.
  /// Commands still waiting for a reply are marked lost; the recording goes on.
  void disconnected(const std::string& why, bool waiting = false);
  /// One byte from the board at session time t.
  void feed(char byte, double t);
  /// A disturbance of the simulated plant (a load, an input offset, a part change) at session
  /// time t: marked on the page, and an edge it falls in is not scored against the bound.
  void markDisturbance(double t, const std::string& label);
  /// The next byte to send to the board, if any (the simulator takes one at a time).
  bool nextByte(char& c);
  /// Every byte waiting for the board (a port writes them at once).
  std::string takeBytes();
  /// Queues "tm plain" when this connection switched the board to checked lines (the link
  /// writes it before it closes, so that a plotter reading the board next gets the seed's
  /// lines); true when it did.
  bool restorePlain();

  // The web server.
  struct Submitted {
    bool accepted = false;
    uint64_t id = 0;
    std::string error;     ///< why not accepted
    bool invalid = false;  ///< the line itself was refused (not the moment: no board, busy)
  };
  /// Queues a command line (without "\n") for the board, which gets one at a time: the next
  /// when the last one's reply came or timed out (the firmware has room for a few replies and
  /// a short receive buffer). Refused here: a blank line, one longer than the bench link takes
  /// (32 bytes) or with bytes that are not printable ASCII, more than kMaxQueued waiting, and any
  /// command while no board is connected. Everything else is the firmware's to judge.
  Submitted submit(const std::string& line, const std::string& origin = "page");
  /// The hello event's data and the cursor to follow the events from.
  std::string snapshot(uint64_t& cursor) const;
  /// Waits up to timeout for events after cursor; appends them as SSE text ("event: ...\ndata:
  /// ...\n\n") and moves the cursor. False when nothing came (or the session stopped).
  bool waitEvents(uint64_t& cursor, std::string& sse, std::chrono::milliseconds timeout);

  // The main thread.
  /// Replies overdue, the CSV every csvEvery seconds.
  void housekeeping();
  /// Writes the CSV now (atomically: a temporary file renamed into place); throws
  /// std::runtime_error when it cannot.
  void writeCsv();
  /// Marks the session stopped, wakes the event streams, ends the last edge, writes the CSV.
  void finish();
  bool stopped() const { return stopped_; }

  size_t samples() const;
  double lastTime() const;  ///< session s of the last byte received (0 before any)
  uint64_t connections() const;
  const SessionConfig& config() const { return config_; }

 private:
  void addLine(const telemetry::LineAssembler::Line& line);
  void addRecord(telemetry::Record record);
  void addReply(const telemetry::LineAssembler::Line& line);
  void endRun();
  void reportEdge(const sim::Edge& edge, bool complete);
  nlohmann::json boundFor(const sim::Edge& edge);
  void publish(const std::string& name, const nlohmann::json& data);
  void publishCommand(const CommandRecord& c);
  void publishStatus();
  nlohmann::json commandJson(const CommandRecord& c) const;
  Submitted submitLocked(const std::string& line, const std::string& origin);
  void sendNextLocked();
  /// Marks every command not yet answered (sent or queued) lost.
  void loseWaiting();
  /// Why an edge is no measurement of the controller ("" when it is): a command that changed
  /// the loop during it, or a start away from rest.
  std::string edgeDisturbance(const sim::Edge& edge) const;
  void markStatus(const std::string& state, double t);

  SessionConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable eventsChanged_;
  std::atomic<bool> stopped_{false};

  // Bytes in.
  telemetry::LineAssembler assembler_;
  telemetry::Telemetry telemetry_;  ///< every record of the session (the CSV), replies, rejects
  double lastByteT_ = 0;
  // The current connection's run: its records, for the edges.
  std::vector<telemetry::Record> run_;
  size_t edgeStart_ = 0;                   ///< index in run_ of the current edge's first record
  std::optional<sim::Edge> edgeToReport_;  ///< ended at the last record, reported at the next
  bool connected_ = false;
  bool stateAsked_ = false;         ///< "?" sent on this connection
  bool formatDecided_ = false;      ///< plain or checked seen on this connection
  bool switchedToChecked_ = false;  ///< "tm checked" sent on this connection
  uint64_t connections_ = 0;
  std::string statusState_ = "waiting", statusText_ = "starting";
  std::map<std::pair<long, long>, nlohmann::json> bounds_;
  std::vector<nlohmann::json> edges_;

  // Bytes out.
  std::deque<char> outgoing_;
  std::atomic<bool> haveOutgoing_{false};
  std::vector<CommandRecord> commands_;
  std::deque<uint64_t> pending_;          ///< ids waiting for a reply (one at most), oldest first
  std::deque<uint64_t> queued_;           ///< ids accepted, not yet sent
  std::vector<size_t> connectionStarts_;  ///< index in telemetry_.records of each run's first
  std::vector<nlohmann::json> statusMarks_;       ///< {t, state} of every connect and loss
  std::vector<nlohmann::json> disturbanceMarks_;  ///< {t, label} of each disturbance

  // The controller as the board last described it.
  nlohmann::json board_ = nlohmann::json::object();

  // Events.
  struct Event {
    uint64_t seq;
    std::string text;  ///< SSE text
  };
  std::deque<Event> events_;
  uint64_t nextSeq_ = 1;
  std::deque<nlohmann::json> recentReplies_;

  // CSV.
  size_t csvRows_ = 0;  ///< records in the CSV written last
  std::chrono::steady_clock::time_point csvWritten_;
};

}  // namespace dashboard
}  // namespace lazo
