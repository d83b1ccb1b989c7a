// The dashboard's hub without a browser: a host-native run's lines fed byte by byte give the
// edges that findEdges gives over the whole run, with the time-optimal bound; commands are queued,
// matched with their replies and refused when they cannot be sent; the CSV is t,r,y,u.
#include <gtest/gtest.h>
#include <poll.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>

#include "firmware/core/telemetry.hpp"
#include "host/board/bench_link.hpp"
#include "host/control/time_optimal.hpp"
#include "host/dashboard/links.hpp"
#include "host/dashboard/server.hpp"
#include "host/dashboard/session.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/host_run.hpp"
#include "host/telemetry/csv.hpp"
#include "tests/board/board_test_support.hpp"

namespace lazo {
namespace {

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "lazo_dashboard_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void feedLine(dashboard::Session& s, const std::string& text, double t) {
  for (char c : text + "\r\n") s.feed(c, t);
}

// The firmware's checked line, without its "\r\n".
std::string checkedLine(uint16_t r, uint16_t y, uint16_t u, uint16_t n) {
  char buf[core::kTelemetryLineMax];
  const uint8_t length = core::formatCheckedTelemetryLine(buf, r, y, u, n);
  return std::string(buf, length - 2);
}

std::string telemetryLine(const telemetry::Record& r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "r:%.2f\ty:%.2f\tu:%.2f", r.r, r.y, r.u);
  return buf;
}

nlohmann::json state(const dashboard::Session& s) {
  uint64_t cursor = 0;
  return nlohmann::json::parse(s.snapshot(cursor));
}

// A session on the seed's plant, connected, at rest at 1 V at t = 0.1 s, its automatic "?"
// answered: commands submitted next go out at once.
struct SessionAtRest {
  static dashboard::SessionConfig configFor(const std::string& csv) {
    dashboard::SessionConfig config;
    config.csvPath = scratch(csv);
    config.plant = plant::RcLadder();
    return config;
  }
  explicit SessionAtRest(const std::string& csv) : session(configFor(csv)) {
    session.connected("test");
    feedLine(session, "r:1.00\ty:1.00\tu:1.00", 0.1);
    feedLine(session, "#sf crc=1", 0.12);  // the state's last line: "?" answered
  }
  dashboard::Session session;
};

TEST(DashboardSession, EdgesAreThoseOfTheWholeRunWithTheirBound) {
  sim::Scenario scenario;
  scenario.duration = 30;
  const auto run = sim::runHostNative(scenario);
  const auto& records = run.telemetry.records;
  dashboard::SessionConfig config;
  config.csvPath = scratch("edges.csv");
  config.plant = scenario.plant;
  dashboard::Session session(config);
  session.connected("test");
  for (const auto& r : records) feedLine(session, telemetryLine(r), r.t);
  session.disconnected("the run ended");
  const auto expected = sim::findEdges(records);
  const auto edges = state(session)["edges"];
  ASSERT_EQ(edges.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) {
    const auto& e = expected[k];
    const auto& j = edges[k];
    EXPECT_DOUBLE_EQ(j["t"].get<double>(), e.t) << k;
    EXPECT_DOUBLE_EQ(j["from"].get<double>(), e.from) << k;
    EXPECT_DOUBLE_EQ(j["final_value"].get<double>(), e.metrics.finalValue) << k;
    EXPECT_DOUBLE_EQ(j["overshoot_percent"].get<double>(), e.metrics.overshootPercent) << k;
    EXPECT_EQ(j["settling_time"].is_null(), !e.metrics.settlingTime) << k;
    if (e.metrics.settlingTime) {
      EXPECT_DOUBLE_EQ(j["settling_time"].get<double>(), *e.metrics.settlingTime) << k;
    }
    // Every edge but the last ended at the next one; the last with the run.
    EXPECT_EQ(j["complete"].get<bool>(), k + 1 < expected.size()) << k;
    const double bound =
        control::minimumSettlingTime(scenario.plant.model(), e.from, e.to).settlingTime;
    EXPECT_DOUBLE_EQ(j["bound"].get<double>(), bound) << k;
    if (e.metrics.settlingTime) {
      EXPECT_NEAR(j["ratio"].get<double>(), *e.metrics.settlingTime / bound, 1e-12) << k;
    }
  }
  // Seed figures: 1 -> 3.5 V bound 2.69 s (README), the PI settles in 4.10 s.
  EXPECT_NEAR(edges[2]["bound"].get<double>(), 2.69, 1e-9);
  EXPECT_NEAR(edges[2]["ratio"].get<double>(), 4.10 / 2.69, 1e-3);
}

TEST(DashboardSession, ADisturbanceIsMarkedAndItsEdgeNotScored) {
  // The simulated plant's load at 20 s (`lazo dashboard --sim --load 100k@20`): on the page as a
  // marker, and the edge it falls in (18..24 s) carries why it is no measurement of the
  // controller; the edges before and after it are scored.
  sim::Scenario scenario;
  scenario.duration = 36;
  scenario.disturbances.events = {{plant::Disturbance::Kind::kLoad, 20, 470e3}};
  const auto run = sim::runHostNative(scenario);
  dashboard::SessionConfig config;
  config.csvPath = scratch("disturbed.csv");
  config.plant = scenario.plant;
  dashboard::Session session(config);
  session.connected("test");
  session.markDisturbance(20, "470 kOhm load at 20 s");
  for (const auto& r : run.telemetry.records) feedLine(session, telemetryLine(r), r.t);
  session.disconnected("the run ended");
  const auto j = state(session);
  ASSERT_EQ(j["disturbance_marks"].size(), 1u);
  EXPECT_EQ(j["disturbance_marks"][0]["t"].get<double>(), 20.0);
  EXPECT_EQ(j["disturbance_marks"][0]["label"], "470 kOhm load at 20 s");
  int disturbed = 0;
  for (const auto& e : j["edges"]) {
    const double t = e["t"].get<double>();
    if (t > 17 && t < 19) {
      ASSERT_TRUE(e["disturbed"].is_string());
      EXPECT_EQ(e["disturbed"], "470 kOhm load at 20 s during the edge");
      EXPECT_TRUE(e["ratio"].is_null());
      ++disturbed;
    } else if (t > 1) {
      EXPECT_TRUE(e["disturbed"].is_null()) << t;
    }
  }
  EXPECT_EQ(disturbed, 1);
}

TEST(DashboardSession, WithoutThePlantNoBound) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("noplant.csv");
  dashboard::Session session(config);
  session.connected("test");
  feedLine(session, "r:3.50\ty:0.00\tu:5.00", 0.1);
  feedLine(session, "r:3.50\ty:1.00\tu:5.00", 0.2);
  feedLine(session, "r:1.00\ty:2.00\tu:0.00", 0.3);
  feedLine(session, "r:1.00\ty:1.90\tu:0.00", 0.4);  // the edge ended at 0.2 s is reported now
  const auto edges = state(session)["edges"];
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_TRUE(edges[0]["bound"].is_null());
  EXPECT_NE(edges[0]["bound_note"].get<std::string>().find("plant unknown"), std::string::npos);
}

// With checkedTelemetry (`lazo dashboard --port`), a board that sends plain lines is switched to
// checked ones before the state is asked for, and back when the dashboard stops; a board that
// already sends checked lines is left as it is.
TEST(DashboardSession, SwitchesAPlainBoardToCheckedLinesAndBack) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("checked.csv");
  config.checkedTelemetry = true;
  dashboard::Session session(config);
  session.connected("test");
  feedLine(session, "r:3.50\ty:0.00\tu:5.00", 0.1);
  // One command at a time: the "?" goes once "tm checked" is answered.
  EXPECT_EQ(session.takeBytes(), "tm checked\n");
  feedLine(session, "#ok link tm=checked rx=0 bad=0", 0.15);
  EXPECT_EQ(state(session)["commands"][0]["state"], "ok");
  EXPECT_EQ(session.takeBytes(), "?\n");
  feedLine(session, "#sf crc=26861", 0.16);  // the state's last line answers "?"
  EXPECT_TRUE(session.restorePlain());
  EXPECT_EQ(session.takeBytes(), "tm plain\n");
  EXPECT_FALSE(session.restorePlain());  // once
  // A new connection to a board already sending checked lines: only the state is asked for.
  session.connected("again");
  feedLine(session, checkedLine(350, 0, 500, 7), 0.2);
  EXPECT_EQ(session.takeBytes(), "?\n");
  EXPECT_FALSE(session.restorePlain());
}

// The recording knows its controller: the state is asked again after a reset (a power cycle may
// come back with the EEPROM's settings), and the CSV's header names what the board ran.
TEST(DashboardSession, AsksTheStateAfterAResetAndWritesTheControllerIntoTheCsv) {
  SessionAtRest rest("controller.csv");
  dashboard::Session& session = rest.session;
  EXPECT_EQ(session.takeBytes(), "?\n");  // at the connection's first line, answered
  for (const char* line :
       {"#boot lazo v=0.5 reset=power-on start=cold", "#pi k=2.2000 z=0.95000 aw=none",
        "#loop ctl=state-feedback lim=0..255", "#sf crc=26861 rec=1"}) {
    feedLine(session, line, 0.3);
  }
  feedLine(session, "r:1.00\ty:1.00\tu:1.00", 0.4);
  EXPECT_EQ(session.takeBytes(), "?\n");
  session.writeCsv();
  const telemetry::Table t = telemetry::readCsv(rest.session.config().csvPath);
  ASSERT_EQ(t.comments.size(), 1u);
  EXPECT_EQ(t.comments[0],
            "controller t=0.300 ctl=state-feedback k=2.2000 z=0.95000 aw=none sf_crc=26861");
  EXPECT_EQ(state(session)["controllers"][0]["law"], "state-feedback");
}

TEST(DashboardSession, CommandsAreMatchedWithTheirReplies) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("commands.csv");
  dashboard::Session session(config);
  EXPECT_FALSE(session.submit("k 2 0.9594").accepted);  // no board yet
  session.connected("test");
  // The first telemetry line makes the dashboard ask for the state.
  feedLine(session, "r:3.50\ty:0.00\tu:5.00", 0.1);
  EXPECT_EQ(session.takeBytes(), "?\n");
  const auto k = session.submit("k 2 0.9594");
  ASSERT_TRUE(k.accepted);
  const auto bad = session.submit("k 9 0.9594");
  ASSERT_TRUE(bad.accepted);  // the firmware judges it
  // Each command waits for the one before it to be answered (the firmware has room for few
  // replies): nothing more goes out while "?" is unanswered.
  EXPECT_EQ(state(session)["commands"][1]["state"], "queued");
  char c;
  std::string sent;
  while (session.nextByte(c)) sent += c;
  EXPECT_EQ(sent, "");
  for (const char* line : {"#fw lazo v=0.3 reset=power-on start=cold",
                           "#pi k=1.5995 z=0.95943 aw=none", "#ee status=blank slot=-1 seq=0"}) {
    feedLine(session, line, 0.2);
  }
  EXPECT_EQ(session.takeBytes(), "");  // "#ee" is not the state's end
  feedLine(session, "#sf crc=26861", 0.2);
  EXPECT_EQ(session.takeBytes(), "k 2 0.9594\n");
  feedLine(session, "#ok pi k=2.0000 z=0.95941 aw=none", 0.2);
  EXPECT_EQ(session.takeBytes(), "k 9 0.9594\n");
  feedLine(session, "#err range k", 0.2);
  const auto j = state(session);
  const auto& commands = j["commands"];
  ASSERT_EQ(commands.size(), 3u);
  EXPECT_EQ(commands[0]["text"], "?");
  EXPECT_EQ(commands[0]["state"], "ok");
  EXPECT_EQ(commands[0]["origin"], "dashboard");
  EXPECT_EQ(commands[1]["state"], "ok");
  EXPECT_EQ(commands[1]["reply"], "#ok pi k=2.0000 z=0.95941 aw=none");
  EXPECT_EQ(commands[2]["state"], "err");
  EXPECT_EQ(commands[2]["reply"], "#err range k");
  // What the refusal means, with the range from the core (kMaxGainTimes1e4 = 40117).
  EXPECT_NE(commands[2]["explanation"].get<std::string>().find("K 0.0001..4.0117 V/V"),
            std::string::npos)
      << commands[2]["explanation"];
  // The controller as the board last described it: the acknowledgement's line.
  EXPECT_EQ(j["board"]["pi"]["k"], "2.0000");
  EXPECT_EQ(j["board"]["ee"]["status"], "blank");

  for (const char* refused :
       {"", "   ", "a line that is far longer than thirty-two bytes", "k 2\n0.9", "k 2\x01"}) {
    EXPECT_FALSE(session.submit(refused).accepted) << refused;
  }
  // A lost board: what waits for a reply is lost, the state says so.
  ASSERT_TRUE(session.submit("save").accepted);
  ASSERT_TRUE(session.submit("load").accepted);  // queued behind it
  session.disconnected("unplugged");
  const auto after = state(session);
  EXPECT_EQ(after["commands"].back()["state"], "lost");
  EXPECT_EQ(after["commands"][after["commands"].size() - 2]["state"], "lost");
  EXPECT_EQ(after["status"]["state"], "lost");
  EXPECT_EQ(session.takeBytes(), "");
}

TEST(DashboardSession, UnansweredCommandsTimeOut) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("timeout.csv");
  config.replyTimeout = 0.05;
  dashboard::Session session(config);
  session.connected("test");
  ASSERT_TRUE(session.submit("auto").accepted);
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  session.housekeeping();
  EXPECT_EQ(state(session)["commands"].back()["state"], "timeout");
  EXPECT_EQ(state(session)["commands"].back()["explanation"],
            "no reply within 0.05 s (the board may still run it)");
  // Its late answer is not taken for the next command's.
  EXPECT_EQ(session.takeBytes(), "auto\n");
  ASSERT_TRUE(session.submit("zz").accepted);
  EXPECT_EQ(session.takeBytes(), "zz\n");
  feedLine(session, "#ok out mode=auto u=1.00", 0.2);
  EXPECT_EQ(state(session)["commands"].back()["state"], "sent");
  feedLine(session, "#err unknown ", 0.3);
  EXPECT_EQ(state(session)["commands"].back()["state"], "err");
}

// Which reply answers which command (board::replyAnswers): by the acknowledgement's tag, or the
// command word an "#err" names.
TEST(BenchReplies, AnAnswerBelongsToItsCommand) {
  EXPECT_TRUE(board::replyAnswers("k 2 0.95", "#ok pi k=2.0000 z=0.95001 aw=none"));
  EXPECT_TRUE(board::replyAnswers("aw none", "#ok pi k=2.0000 z=0.95001 aw=none"));
  EXPECT_FALSE(board::replyAnswers("ref 2.2", "#ok pi k=2.0000 z=0.95001 aw=none"));
  EXPECT_TRUE(board::replyAnswers("u 1.5", "#ok out mode=manual u=1.51"));
  EXPECT_TRUE(board::replyAnswers("auto", "#ok out mode=auto u=1.51"));
  EXPECT_TRUE(board::replyAnswers("defaults", "#ok defaults"));
  EXPECT_TRUE(board::replyAnswers("save", "#ok save slot=0 seq=1"));
  EXPECT_TRUE(board::replyAnswers("ref 2,5", "#err syntax ref"));
  EXPECT_FALSE(board::replyAnswers("k 9 1", "#err syntax ref"));
  EXPECT_TRUE(board::replyAnswers("zz", "#err unknown "));
  EXPECT_FALSE(board::replyAnswers("k 9 1", "#err unknown "));
  EXPECT_FALSE(board::replyAnswers("k 2 0.95", "#pi k=2.0000 z=0.95001 aw=none"));  // state
}

// At most eight commands wait to be sent; the ninth is refused with the reason.
TEST(DashboardSession, AFullQueueRefusesWithTheReason) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("queue.csv");
  dashboard::Session session(config);
  session.connected("test");
  ASSERT_TRUE(session.submit("auto").accepted);  // sent, waits for its reply
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(session.submit("u 1." + std::to_string(i)).accepted);
  const auto ninth = session.submit("u 2");
  EXPECT_FALSE(ninth.accepted);
  EXPECT_NE(ninth.error.find("busy: 8 commands queued behind the one the board is answering"),
            std::string::npos)
      << ninth.error;
  EXPECT_EQ(session.takeBytes(), "auto\n");
}

// An edge is scored against the bound only when it is the controller's own: not when a command
// changed the loop during it (here manual mode), nor when it started away from rest. Edges are
// reported one sample after their end (the reply to a command that ended one comes then).
TEST(DashboardSession, EdgesWithACommandInsideOrNotFromRestAreNotScored) {
  SessionAtRest atRest("disturbed.csv");
  dashboard::Session& session = atRest.session;
  feedLine(session, "r:3.50\ty:1.00\tu:5.00", 0.2);  // edge A, from rest
  feedLine(session, "r:3.50\ty:1.20\tu:5.00", 0.3);
  ASSERT_TRUE(session.submit("u 1.5").accepted);
  feedLine(session, "#ok out mode=manual u=1.50", 0.35);  // during A
  feedLine(session, "r:3.50\ty:1.40\tu:1.50", 0.4);
  feedLine(session, "r:1.00\ty:1.60\tu:1.50", 0.5);  // edge B: y was 1.4 V, not at 3.5 V
  feedLine(session, "r:1.00\ty:1.50\tu:1.50", 0.6);
  feedLine(session, "r:3.50\ty:1.40\tu:1.50", 0.7);
  feedLine(session, "r:3.50\ty:1.50\tu:1.50", 0.8);
  const auto edges = state(session)["edges"];
  ASSERT_EQ(edges.size(), 2u) << edges.dump();  // A and B (the start has no step)
  EXPECT_NE(edges[0]["disturbed"].get<std::string>().find("'u 1.5' at t = 0.35 s during the edge"),
            std::string::npos)
      << edges[0].dump();
  EXPECT_TRUE(edges[0]["ratio"].is_null());
  // Not from rest is the engine's verdict (host/analysis/edges.hpp), as in every report.
  EXPECT_FALSE(edges[1]["measured"].get<bool>());
  EXPECT_NE(edges[1]["not_measured"].get<std::string>().find("not from rest: y 1.40 V at the edge, "
                                                             "r was 3.50 V"),
            std::string::npos)
      << edges[1].dump();
  EXPECT_TRUE(edges[1]["ratio"].is_null());
}

// The command that starts an edge (its reply after the edge's first sample, as simavr sends it)
// does not disturb it; the one that ends it before the output held the band for a second does.
TEST(DashboardSession, TheCommandThatStartsAnEdgeIsItsOwnTheOneThatCutsItIsNot) {
  SessionAtRest atRest("started.csv");
  dashboard::Session& session = atRest.session;
  feedLine(session, "r:1.00\ty:1.00\tu:1.00", 0.2);
  ASSERT_TRUE(session.submit("ref 2.5").accepted);
  feedLine(session, "r:2.50\ty:1.00\tu:2.00", 0.3);  // edge E1
  feedLine(session, "#ok ref src=fixed now=fixed r=2.50", 0.34);
  feedLine(session, "r:2.50\ty:1.50\tu:2.00", 0.4);
  feedLine(session, "r:2.50\ty:2.00\tu:2.00", 0.5);
  ASSERT_TRUE(session.submit("ref 1").accepted);
  feedLine(session, "r:1.00\ty:2.20\tu:1.00", 0.6);  // edge E2 cuts E1
  feedLine(session, "#ok ref src=fixed now=fixed r=1.00", 0.64);
  feedLine(session, "r:1.00\ty:2.00\tu:1.00", 0.7);
  const auto edges = state(session)["edges"];
  ASSERT_EQ(edges.size(), 1u) << edges.dump();
  const std::string why = edges[0]["disturbed"].get<std::string>();
  EXPECT_NE(why.find("ended by 'ref 1' at t = 0.64 s before it held the band for 1 s"),
            std::string::npos)
      << why;
  EXPECT_EQ(why.find("ref 2.5"), std::string::npos) << why;
}

// A reconnection's first sample carries "gap", live and in the snapshot, so the page breaks its
// lines there; the snapshot keeps where the board was lost and came back.
TEST(DashboardSession, AReconnectionIsAGapWithItsMarks) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("gap.csv");
  dashboard::Session session(config);
  session.connected("first");
  feedLine(session, "r:3.50\ty:0.00\tu:5.00", 1.0);
  session.disconnected("lost");
  session.connected("second");
  feedLine(session, "r:3.50\ty:0.10\tu:5.00", 9.0);
  const auto j = state(session);
  ASSERT_EQ(j["samples"].size(), 2u);
  EXPECT_FALSE(j["samples"][0]["gap"].get<bool>());
  EXPECT_TRUE(j["samples"][1]["gap"].get<bool>());
  // Lost where the last byte came, connected where the lines resume; once each.
  session.disconnected("lost again, other words");
  ASSERT_EQ(j["status_marks"].size(), 2u) << j["status_marks"].dump();
  EXPECT_EQ(j["status_marks"][0]["state"], "lost");
  EXPECT_DOUBLE_EQ(j["status_marks"][0]["t"].get<double>(), 1.0);
  EXPECT_EQ(j["status_marks"][1]["state"], "connected");
  EXPECT_DOUBLE_EQ(j["status_marks"][1]["t"].get<double>(), 9.0);
  EXPECT_EQ(state(session)["status_marks"].size(), 3u);  // the second loss: a run had started
}

TEST(DashboardSession, TheCsvHoldsEveryRunWithIncreasingTime) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("runs.csv");
  dashboard::Session session(config);
  session.connected("first");
  feedLine(session, "r:3.50\ty:0.00\tu:5.00", 1.0);
  feedLine(session, "r:3.50\ty:0.10\tu:5.00", 1.0);  // read in the same chunk
  feedLine(session, "garbage", 1.0);
  session.disconnected("lost");
  session.connected("second");
  feedLine(session, "r:1.00\ty:0.20\tu:0.00", 2.0);
  session.finish();
  const auto records = telemetry::readRecords(config.csvPath);  // throws unless t increases
  ASSERT_EQ(records.size(), 3u);
  EXPECT_DOUBLE_EQ(records[0].t, 1.0);
  EXPECT_NEAR(records[1].t, 1.0 + 1e-6, 1e-12);
  EXPECT_DOUBLE_EQ(records[2].y, 0.20);
  EXPECT_EQ(state(session)["rejected"], 1);
  EXPECT_TRUE(session.stopped());
}

TEST(DashboardSession, EventsFollowTheSnapshot) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("events.csv");
  dashboard::Session session(config);
  uint64_t cursor = 0;
  (void)session.snapshot(cursor);
  session.connected("test");
  feedLine(session, "r:3.50\ty:0.00\tu:5.00", 0.1);
  std::string sse;
  ASSERT_TRUE(session.waitEvents(cursor, sse, std::chrono::milliseconds(10)));
  EXPECT_NE(sse.find("event: status\ndata: {"), std::string::npos);
  EXPECT_NE(sse.find("event: sample\ndata: {\"gap\":false,\"n\":1,\"r\":3.5,\"t\":0.1,\"u\":5.0,"
                     "\"y\":0.0}"),
            std::string::npos)
      << sse;
  EXPECT_NE(sse.find("event: command\ndata: {"), std::string::npos);  // the "?"
  sse.clear();
  EXPECT_FALSE(session.waitEvents(cursor, sse, std::chrono::milliseconds(10)));
  EXPECT_TRUE(sse.empty());
}

// The simulated UNO behind the session: commands reach the firmware through pollInput, and what
// was saved survives the simulator's restart.
TEST(DashboardSimLink, CommandsReachTheFirmwareAndTheEepromSurvivesARestart) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("simlink.csv");
  dashboard::Session session(config);
  dashboard::SimLinkConfig link;
  link.scenario.duration = 10;
  link.pace = 20;  // 0.5 s of wall time per run
  link.restartPause = 0.05;
  std::atomic<bool> stop{false};
  std::thread thread([&] { dashboard::runSimLink(session, link, stop); });
  const auto waitFor = [&](const std::function<bool(const nlohmann::json&)>& done) {
    for (int i = 0; i < 400; ++i) {
      if (done(state(session))) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  };
  const auto pi = [](const nlohmann::json& j) {
    return j["board"].contains("pi") ? j["board"]["pi"]["k"].get<std::string>() : "";
  };
  EXPECT_TRUE(waitFor([&](const nlohmann::json& j) { return pi(j) == "1.5995"; }));
  ASSERT_TRUE(session.submit("k 2.2 0.95").accepted);
  ASSERT_TRUE(session.submit("save").accepted);
  EXPECT_TRUE(waitFor([](const nlohmann::json& j) {
    return j["commands"].size() >= 3 && j["commands"][2]["state"] == "ok";
  }));
  const uint64_t before = session.connections();
  // The next run boots from the EEPROM the last one wrote.
  EXPECT_TRUE(waitFor([&](const nlohmann::json& j) {
    return j["status"]["connections"].get<uint64_t>() > before && j["board"].contains("ee") &&
           j["board"]["ee"]["t"].get<double>() > j["commands"][2]["t_reply"].get<double>() + 1;
  }));
  stop = true;
  thread.join();
  const auto j = state(session);
  EXPECT_EQ(j["commands"][1]["reply"], "#ok pi k=2.2001 z=0.95003 aw=none");
  EXPECT_EQ(pi(j), "2.2001");
  EXPECT_EQ(j["board"]["ee"]["status"], "loaded");
  EXPECT_EQ(j["board"]["boot"]["start"], "cold");
}

// The port link on a pty that held part of an old line when it opened: the stale bytes and the
// rest of their line are not telemetry, and a command the page sent meanwhile reaches the board
// only after its first whole line (a UNO's bootloader keeps it quiet for a second).
TEST(DashboardPortLink, NothingIsSentBeforeTheBoardsFirstWholeLine) {
  lazo::board_test::Pty pty;
  pty.holdRawSlave();
  pty.send("r:1.00\ty:0.9");  // held by the adapter
  dashboard::SessionConfig config;
  config.csvPath = scratch("port_gate.csv");
  dashboard::Session session(config);
  std::atomic<bool> stop{false};
  dashboard::PortLinkConfig link;
  link.port = pty.slave;
  std::thread linkThread([&] { dashboard::runPortLink(session, link, stop); });
  for (int i = 0; i < 100 && session.connections() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(session.submit("k 2.4 0.9594", "test").accepted);
  pollfd fd{pty.master, POLLIN, 0};
  pty.send("8\tu:1.00\r\n");  // the rest of the old line
  const bool wroteEarly = ::poll(&fd, 1, 300) != 0;
  pty.send("#boot lazo v=0.5 reset=external start=warm\r\nr:1.00\ty:1.00\tu:1.00\r\n");
  std::string received;
  for (int i = 0; i < 100 && received.find("k 2.4") == std::string::npos; ++i) {
    if (::poll(&fd, 1, 20) <= 0) continue;
    char buf[64];
    const ssize_t n = ::read(pty.master, buf, sizeof buf);
    if (n > 0) received.append(buf, size_t(n));
  }
  stop = true;
  linkThread.join();
  EXPECT_FALSE(wroteEarly) << "a command was written before the board's first whole line";
  EXPECT_EQ(received.rfind("k 2.4 0.9594\n", 0), 0u) << received;
  EXPECT_EQ(session.samples(), 1u);
  EXPECT_EQ(state(session)["rejected"], 0) << state(session).dump().substr(0, 400);
}

TEST(DashboardListen, LoopbackOnly) {
  EXPECT_EQ(dashboard::ListenAddress::parse("127.0.0.1:8080").port, 8080);
  EXPECT_EQ(dashboard::ListenAddress::parse("localhost:9000").host, "127.0.0.1");
  EXPECT_EQ(dashboard::ListenAddress::parse("0").port, 0);
  EXPECT_THROW(dashboard::ListenAddress::parse("0.0.0.0:8080"), std::invalid_argument);
  EXPECT_THROW(dashboard::ListenAddress::parse("192.168.1.2:8080"), std::invalid_argument);
  EXPECT_THROW(dashboard::ListenAddress::parse("127.0.0.1:http"), std::invalid_argument);
  EXPECT_THROW(dashboard::ListenAddress::parse("127.0.0.1:70000"), std::invalid_argument);
}

// A foreign image (no lazo descriptor) behind the session: its lines are shown, no command is
// sent to it (not even the "?" at connect), and the page is told why.
TEST(DashboardSimLink, AForeignImageRunsAndGetsNoCommands) {
  dashboard::SessionConfig config;
  config.csvPath = scratch("simlink-foreign.csv");
  config.noBenchLink = "foreign_grid.hex has no lazo descriptor: it does not speak the bench link";
  dashboard::Session session(config);
  dashboard::SimLinkConfig link;
  link.firmware = std::string(LAZO_FOREIGN_DIR) + "/foreign_grid.hex";
  link.foreign = true;
  link.scenario.duration = 3;
  link.pace = 100;  // as fast as it runs (a busy loop: a few times real time)
  link.restartPause = 0.05;
  std::atomic<bool> stop{false};
  std::thread thread([&] { dashboard::runSimLink(session, link, stop); });
  bool lines = false;
  for (int i = 0; i < 1000 && !lines; ++i) {
    lines = state(session)["sample_count"].get<size_t>() >= 10;
    if (!lines) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto refused = session.submit("?");
  stop = true;
  thread.join();
  EXPECT_TRUE(lines);
  EXPECT_FALSE(refused.accepted);
  EXPECT_EQ(refused.error, config.noBenchLink);
  const auto j = state(session);
  EXPECT_TRUE(j["commands"].empty()) << j["commands"];
  EXPECT_EQ(j["config"]["no_bench_link"], config.noBenchLink);
}

}  // namespace
}  // namespace lazo
