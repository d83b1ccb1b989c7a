// The board workflow's parts without hardware: a pty opened here is the serial port, a host-native
// run is the logged bench run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <nlohmann/json.hpp>

#include <stdlib.h>
#include <sys/file.h>
#include <unistd.h>
#include "tests/board/board_test_support.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include "firmware/core/telemetry.hpp"
#include "hal/host/uno_converters.hpp"
#include "host/board/bench_link.hpp"
#include "host/board/compare.hpp"
#include "host/board/doctor.hpp"
#include "host/board/flash.hpp"
#include "host/board/monitor.hpp"
#include "host/board/serial_port.hpp"
#include "host/board/tune.hpp"
#include "host/sim/host_run.hpp"
#include "host/telemetry/csv.hpp"
#include "tests/support/host_app.hpp"

namespace fs = std::filesystem;
using lazo::board_test::Pty;
using lazo::board_test::slurp;

fs::path scratch(const std::string& name) {
  return lazo::board_test::scratch("lazo_board_", name);
}
using lazo::board::Recorder;
using lazo::board::SerialPort;

namespace {

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST(BoardReplay, EveryPotentiometerCountRoundTrips) {
  for (uint16_t n = 0; n < 1024; ++n) {
    const double r = lazo::board::printedReferenceFor(n);
    const uint16_t back = lazo::board::potentiometerCountsFor(r);
    EXPECT_DOUBLE_EQ(lazo::board::printedReferenceFor(back), r) << n;
    // The replayed voltage is read back as exactly that count by the UNO's ADC.
    EXPECT_EQ(lazo::hal::host::adcCode(lazo::board::potentiometerVoltsFor(n)), n);
  }
  EXPECT_DOUBLE_EQ(lazo::board::printedReferenceFor(0), 1.0);
  EXPECT_DOUBLE_EQ(lazo::board::printedReferenceFor(1023), 3.5);
  // Outside the firmware's range: the nearest it can make.
  EXPECT_DOUBLE_EQ(lazo::board::printedReferenceFor(lazo::board::potentiometerCountsFor(4.2)), 3.5);
  EXPECT_DOUBLE_EQ(lazo::board::printedReferenceFor(lazo::board::potentiometerCountsFor(0.0)), 1.0);
}

TEST(BoardReplay, SquareWaveRunReplaysLineForLine) {
  // The seed's square wave, host-native, 13 s: start, 3.5 -> 1 V at 6 s, 1 -> 3.5 V at 12 s.
  lazo::sim::Scenario bench;
  bench.duration = 13;
  const auto log = lazo::sim::runHostNative(bench).telemetry.records;
  ASSERT_EQ(log.size(), 130u);
  lazo::board::CompareConfig config;
  config.timebase = lazo::board::Timebase::kSamples;
  const auto c = lazo::board::compareRecords(log, config);
  EXPECT_EQ(c.simulation, "host-native");
  EXPECT_EQ(c.timebase, "samples");
  ASSERT_EQ(c.simulated.size(), log.size());
  // Switch HIGH with the potentiometer profile makes the same reference as the square wave, so
  // the replay is the same run: every line equal.
  for (size_t i = 0; i < log.size(); ++i) {
    EXPECT_DOUBLE_EQ(c.simulated[i].r, log[i].r) << i;
    EXPECT_DOUBLE_EQ(c.simulated[i].y, log[i].y) << i;
    EXPECT_DOUBLE_EQ(c.simulated[i].u, log[i].u) << i;
  }
  EXPECT_EQ(c.maxOutputDifference, 0.0);
  ASSERT_EQ(c.measuredEdges.size(), 3u);
  ASSERT_EQ(c.simulatedEdges.size(), 3u);
  EXPECT_NEAR(c.measuredEdges[1].t, 6.0, 1e-9);
  EXPECT_NEAR(c.measuredEdges[2].t, 12.0, 1e-9);
  const auto j = lazo::board::comparisonToJson(c);
  EXPECT_EQ(j["edges"].size(), 3u);
  EXPECT_EQ(j["edges"][1]["difference"]["final_value"].get<double>(), 0.0);
  EXPECT_NE(lazo::board::formatComparison(c, "bench.csv").find("simulated (host-native)"),
            std::string::npos);
}

TEST(BoardReplay, APacedLogThatLostLinesIsTimedByItsSamples) {
  // Reference: the same run unpaced and whole, which replays with no difference at all.
  lazo::sim::Scenario bench;
  bench.duration = 8;
  const auto whole = lazo::sim::runHostNative(bench).telemetry.records;
  std::vector<lazo::telemetry::Record> log;
  for (size_t i = 0; i < whole.size(); ++i) {
    if (i % 7 == 3) continue;  // every seventh line lost on the way
    log.push_back(whole[i]);
    log.back().t /= 20;  // paced 20x, seen on the host clock
  }
  ASSERT_EQ(log[3].sample, 4);  // placed on the grid: the lost line left a gap
  lazo::board::CompareConfig config;
  const auto c = lazo::board::compareRecords(log, config);
  EXPECT_EQ(c.timebase, "samples");
  ASSERT_EQ(c.measured.size(), log.size());
  EXPECT_NEAR(c.measured.back().t, whole.back().t - whole.front().t, 1e-9);
  EXPECT_EQ(c.maxOutputDifference, 0.0);  // one line a sample would shift y by up to 0.3 V
}

TEST(BoardReplay, AutoTimebaseSeesAPacedLog) {
  lazo::sim::Scenario bench;
  bench.duration = 2;
  auto log = lazo::sim::runHostNative(bench).telemetry.records;
  lazo::board::CompareConfig config;
  EXPECT_EQ(lazo::board::compareRecords(log, config).timebase, "host");
  for (auto& rec : log) rec.t /= 20;  // `lazo hil --pty --pace 20` seen on the host clock
  const auto c = lazo::board::compareRecords(log, config);
  EXPECT_EQ(c.timebase, "samples");
  ASSERT_FALSE(c.notes.empty());
  EXPECT_EQ(c.maxOutputDifference, 0.0);
  EXPECT_NE(messageOf([&] { lazo::board::compareRecords({log[0]}, config); }).find("at least two"),
            std::string::npos);
}

TEST(BoardRecorder, KeepsEveryLineAndRejectsGarbage) {
  const fs::path dir = scratch("recorder");
  const std::string csv = (dir / "run.csv").string();
  {
    Recorder rec(csv, "");
    EXPECT_EQ(rec.rejectedPath(), (dir / "run.rejected.txt").string());
    // Two lines in one chunk (same host time), garbage, a line split over two reads.
    rec.feed("r:3.50\ty:0.00\tu:5.00\r\nr:3.50\ty:0.01\tu:5.00\r\n", 0.25);
    rec.feed(std::string("\x01\xffnoise\r\n", 9), 0.30);
    rec.feed("r:3.50\ty:0.0", 0.35);
    // Before the end: the journal holds the parsed lines, no final CSV exists yet.
    EXPECT_TRUE(fs::exists(csv + ".part"));
    EXPECT_FALSE(fs::exists(csv));
    const std::string journal = slurp(csv + ".part");
    EXPECT_EQ(std::count(journal.begin(), journal.end(), '\n'), 3);  // header + 2 lines
    // Ends with a partial line that would parse: rejected all the same (its number is cut), but
    // not counted as malformed: the end of the recording cut it.
    rec.feed("3\tu:5.00\r\nr:3.50\ty:0.04\tu:4.9", 0.45);
    rec.finish();
    EXPECT_EQ(rec.linesReceived(), 5u);
    EXPECT_EQ(rec.telemetry().rejected.size(), 1u);
    EXPECT_EQ(rec.partialLines(), 1u);
  }
  EXPECT_FALSE(fs::exists(csv + ".part"));
  const auto records = lazo::telemetry::readRecords(csv);
  ASSERT_EQ(records.size(), 3u);
  EXPECT_DOUBLE_EQ(records[0].t, 0.25);
  EXPECT_DOUBLE_EQ(records[1].t, 0.25 + Recorder::kTimeStep);  // strictly increasing
  EXPECT_DOUBLE_EQ(records[2].t, 0.45);
  EXPECT_DOUBLE_EQ(records[2].y, 0.03);
  const std::string rejected = slurp(dir / "run.rejected.txt");
  EXPECT_NE(rejected.find("\\x01\\xffnoise"), std::string::npos) << rejected;
  EXPECT_NE(rejected.find("partial line"), std::string::npos) << rejected;
  EXPECT_NE(rejected.find("r:3.50\\ty:0.04\\tu:4.9"), std::string::npos) << rejected;
  EXPECT_EQ(std::count(rejected.begin(), rejected.end(), '\n'), 4);  // 2 header lines + 2
}

TEST(BoardRecorder, NoRejectFileWhenAllParse) {
  const fs::path dir = scratch("clean");
  const std::string csv = (dir / "sub" / "log").string();  // parent made, no .csv suffix
  {
    Recorder rec(csv, "");
    rec.feed("r:1.00\ty:0.98\tu:1.23\n", 1.0);
  }  // the destructor finishes
  EXPECT_EQ(lazo::telemetry::readRecords(csv).size(), 1u);
  EXPECT_FALSE(fs::exists(csv + ".rejected.txt"));
  EXPECT_NE(messageOf([&] { Recorder r("/proc/no/such/dir/x.csv", ""); }).find("cannot write"),
            std::string::npos);
}

// A monitor whose port does not open: what the run created goes, what was there stays.
TEST(BoardRecorder, DiscardLeavesNoFolderItCreatedAndKeepsEverythingElse) {
  const fs::path dir = scratch("discard");
  fs::create_directories(dir / "kept");
  std::ofstream(dir / "kept" / "old.txt") << "a previous run's file\n";
  {
    Recorder rec((dir / "new" / "deeper" / "run.csv").string(),
                 (dir / "kept" / "fresh" / "r.txt").string());
    EXPECT_TRUE(fs::exists(dir / "new" / "deeper" / "run.csv.part"));
    rec.discard();
  }
  EXPECT_FALSE(fs::exists(dir / "new"));
  EXPECT_FALSE(fs::exists(dir / "kept" / "fresh"));
  EXPECT_EQ(slurp(dir / "kept" / "old.txt"), "a previous run's file\n");
  // A previous run's journal refuses the run; the folder made for the reject file goes too.
  std::ofstream(dir / "kept" / "run.csv.part") << "t,r,y,u\n0,1,1,1\n";
  EXPECT_NE(messageOf([&] {
              Recorder r((dir / "kept" / "run.csv").string(), (dir / "other" / "r.txt").string());
            }).find("run.csv.part is left from an interrupted run"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "other"));
  EXPECT_EQ(slurp(dir / "kept" / "run.csv.part"), "t,r,y,u\n0,1,1,1\n");
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);  // old.txt and the journal: no temporary left
}

// The firmware's checked line, with its "\r\n".
std::string checkedLine(uint16_t r, uint16_t y, uint16_t u, uint16_t n) {
  char buf[lazo::core::kTelemetryLineMax];
  return std::string(buf, lazo::core::formatCheckedTelemetryLine(buf, r, y, u, n));
}

// Checked lines are placed by their sample numbers: a lost line (n = 6) or one whose CRC fails
// (n = 8, one digit changed) leaves a gap in t and is counted; after "#ok link tm=plain" plain
// lines are taken again, numbered on from the last one.
TEST(BoardBenchLink, ChecksLinesByTheirSampleNumbers) {
  Pty pty;
  SerialPort port(pty.slave, 9600);
  lazo::board::BenchLink link(port, 1.0);
  std::string corrupted = checkedLine(350, 120, 500, 8);
  corrupted[11] = corrupted[11] == '2' ? '3' : '2';  // a digit of y
  // A board's first line after the open is its boot line (a UNO resets when the port opens).
  pty.send("#boot lazo v=0.5 reset=external start=warm\r\nr:3.50\ty:1.00\tu:5.00\r\n" +
           checkedLine(350, 110, 500, 5) + checkedLine(350, 115, 500, 7) + corrupted +
           checkedLine(350, 125, 500, 9) +
           "#ok link tm=plain rx=0 bad=0\r\nr:3.50\ty:1.30\tu:5.00\r\n");
  link.collect(5);
  const auto& s = link.samples();
  ASSERT_EQ(s.size(), 5u);
  const double t[] = {0.0, 0.1, 0.3, 0.5, 0.6};
  for (size_t i = 0; i < s.size(); ++i) EXPECT_NEAR(s[i].t, t[i], 1e-9) << i;
  EXPECT_DOUBLE_EQ(s[3].y, 1.25);
  EXPECT_EQ(link.lostSamples(), 2u);  // n = 6 and the corrupted n = 8
  EXPECT_EQ(link.rejectedLines(), 1u);
}

// The firmware's answer to `?` (its state lines), with the #pi line given.
std::string boardState(const std::string& piLine) {
  return "#fw lazo v=0.5 reset=power-on start=cold\r\n" + piLine +
         "\r\n"
         "#loop ctl=pi lim=0..255\r\n#out mode=auto u=1.00\r\n"
         "#ref src=switch now=square r=2.50\r\n#sq half=6.0\r\n#cnt n=2 drop=0 miss=0\r\n"
         "#link tm=plain rx=0 bad=0\r\n#ee status=blank slot=-1 seq=0\r\n"
         "#sf crc=26861 rec=55861\r\n";
}

// A board on a pty that boots, answers `?` with state and a `k` command with ackK (none: no
// answer), until the test ends; runTune's message is returned.
std::string tuneAgainstFakeBoard(const std::string& state, const std::string& ackK,
                                 const lazo::board::TuneRequest& request) {
  Pty pty;
  SerialPort port(pty.slave, 9600);
  lazo::board::BenchLink link(port, 0.5);
  std::atomic<bool> done{false};
  std::thread board([&] {
    pty.send("#boot lazo v=0.5 reset=external start=warm\r\nr:1.00\ty:1.00\tu:1.00\r\n");
    std::string in;
    while (!done) {
      pollfd fd{pty.master, POLLIN, 0};
      if (::poll(&fd, 1, 20) <= 0) continue;
      char buf[64];
      const ssize_t n = ::read(pty.master, buf, sizeof buf);
      if (n <= 0) break;
      in.append(buf, size_t(n));
      for (size_t end; (end = in.find('\n')) != std::string::npos; in.erase(0, end + 1)) {
        const std::string line = in.substr(0, end);
        if (line == "?") pty.send(state);
        if (line.rfind("k ", 0) == 0 && !ackK.empty()) pty.send(ackK);
      }
    }
  });
  const std::string why = messageOf([&] { lazo::board::runTune(link, request); });
  done = true;
  board.join();
  return why;
}

// A tune cut off part way (here the board stops answering after the first command) says what the
// board had taken, since it may now run a mix of the old and new settings.
TEST(BoardBenchLink, ATuneCutOffSaysWhatTheBoardTook) {
  lazo::board::TuneRequest request;
  request.gain = 2.4;
  request.controller = lazo::core::ControllerKind::kStateFeedback;
  const std::string why = tuneAgainstFakeBoard(boardState("#pi k=1.5995 z=0.95943 aw=none"),
                                               "#ok pi k=2.4000 z=0.95944 aw=none\r\n", request);
  EXPECT_NE(why.find("the board had acknowledged 1 of 2 commands (k 2.4000 0.95943) and saved "
                     "nothing: it may run a mix of the old and new settings"),
            std::string::npos)
      << why;
}

// A board that answers k=abc (issue 27: "lazo: stod") or a CRC that is no number: the field and
// what it said are named, before anything is sent.
TEST(BoardBenchLink, ATuneAgainstABoardReportingGarbageNamesTheField) {
  lazo::board::TuneRequest zeroOnly;
  zeroOnly.zero = 0.9;  // K comes from the board's k=
  std::string why = tuneAgainstFakeBoard(boardState("#pi k=abc z=0.95943 aw=none"), "", zeroOnly);
  EXPECT_NE(why.find("the board's #pi line says k=abc, not a number"), std::string::npos) << why;
  EXPECT_EQ(why.find("sto"), std::string::npos) << why;
  EXPECT_EQ(why.find("acknowledged"), std::string::npos) << "nothing was to be sent: " << why;
  lazo::board::TuneRequest policyOnly;
  policyOnly.antiWindup = lazo::core::AntiWindup::kNone;  // K and z0 are reported as the board's
  why = tuneAgainstFakeBoard(boardState("#pi k=1.5995 z=0x1p3 aw=none"), "", policyOnly);
  EXPECT_NE(why.find("the board's #pi line says z=0x1p3, not a number"), std::string::npos) << why;
}

// The gate on its own: the stale bytes and the rest of the line they cut into are dropped; the
// first line is passed whole only when its start was seen (after a line end) or it is `#boot`.
TEST(BoardFirstLineGate, DropsWhatThePortHeldAndTheLineItCutInto) {
  using lazo::board::FirstLineGate;
  {
    FirstLineGate gate("r:1.00\ty:0.9");  // part of an old line, waiting at the open
    EXPECT_EQ(gate.pass("8\tu:1.00\r"), "");
    EXPECT_FALSE(gate.talked());
    EXPECT_EQ(gate.pass("\nr:1.00\ty:0.99\tu:1.00\r\n"), "r:1.00\ty:0.99\tu:1.00\r\n");
    EXPECT_TRUE(gate.talked());
    EXPECT_EQ(gate.dropped(), 12u + 10u);
  }
  {
    FirstLineGate gate;  // nothing waiting: the first line may still be cut by the open
    EXPECT_EQ(gate.pass("0\tu:2.00\r\nr:"), "r:");
    EXPECT_FALSE(gate.talked());
    EXPECT_EQ(gate.pass("1.00\ty:1.00\tu:1.00\n"), "1.00\ty:1.00\tu:1.00\n");
    EXPECT_TRUE(gate.talked());
  }
  {
    FirstLineGate gate;  // a board that has just reset starts with its boot line
    EXPECT_EQ(gate.pass("#bo"), "");
    EXPECT_EQ(gate.pass("ot lazo v=0.5\r"), "#boot lazo v=0.5\r");
    EXPECT_TRUE(gate.talked());
  }
  {
    FirstLineGate gate("#ok pi k=2.4000 z=0.95944 aw=none\r\n");  // a whole old line
    EXPECT_EQ(gate.dropped(), 35u);
    EXPECT_FALSE(gate.talked());
    EXPECT_EQ(gate.pass("\r\n"), "\r\n");  // an empty line says nothing
    EXPECT_FALSE(gate.talked());
    EXPECT_EQ(gate.pass("#bo"), "#bo");
  }
}

// A scripted board behind a pty that held part of an old line when the link opened: the stale
// bytes, and the rest of that line arriving after the open, are not "the board talked"; no byte
// is written to the board before its first whole line (here its boot line, 300 ms later, as a
// UNO's bootloader keeps it quiet after the open), and the state is read after it.
TEST(BoardBenchLink, StaleBytesAtTheOpenAreNotTheBoardTalking) {
  Pty pty;
  pty.holdRawSlave();
  pty.send("#ok pi k=2.4000 z=0.95944 aw=none\r\nr:1.00\ty:0.9");  // held by the adapter
  SerialPort port(pty.slave, 9600);
  lazo::board::BenchLink link(port, 2.0);
  std::atomic<bool> done{false}, wroteEarly{false};
  std::thread board([&] {
    const std::string state =
        "#fw lazo v=0.5 reset=external start=warm\r\n#pi k=1.5995 z=0.95943 aw=none\r\n"
        "#loop ctl=pi lim=0..255\r\n#out mode=auto u=1.00\r\n"
        "#ref src=switch now=square r=2.50\r\n#sq half=6.0\r\n#cnt n=2 drop=0 miss=0\r\n"
        "#link tm=plain rx=0 bad=0\r\n#ee status=blank slot=-1 seq=0\r\n"
        "#sf crc=26861 rec=55861\r\n";
    const auto quiet = [&](int ms) {  // true when the host wrote nothing meanwhile
      pollfd fd{pty.master, POLLIN, 0};
      return ::poll(&fd, 1, ms) == 0;
    };
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    pty.send("8\tu:1.00\r\n");  // the rest of the old line
    if (!quiet(300)) wroteEarly = true;
    pty.send("#boot lazo v=0.5 reset=external start=warm\r\n");
    std::string in;
    while (!done) {
      if (quiet(20)) continue;
      char buf[64];
      const ssize_t n = ::read(pty.master, buf, sizeof buf);
      if (n <= 0) break;
      in.append(buf, size_t(n));
      for (size_t end; (end = in.find('\n')) != std::string::npos; in.erase(0, end + 1)) {
        if (in.substr(0, end) == "?") pty.send(state);
      }
    }
  });
  lazo::board::BoardState state;
  const std::string why = messageOf([&] {
    link.waitForBoard();
    state = link.state();
  });
  done = true;
  board.join();
  EXPECT_EQ(why, "(no exception)");
  EXPECT_FALSE(wroteEarly) << "a command was written before the board's first whole line";
  EXPECT_EQ(state.at("fw", "reset"), "external");
  EXPECT_EQ(link.droppedAtOpen(), 47u + 10u);
  ASSERT_FALSE(link.log().empty());
  EXPECT_EQ(link.log().front(), "0\t#boot lazo v=0.5 reset=external start=warm");
  EXPECT_TRUE(link.samples().empty());
  EXPECT_EQ(link.rejectedLines(), 0u);
}

// lazo monitor --commands on the same kind of port: the typed command waits for the board's
// first whole line, and the stale bytes are neither telemetry nor malformed lines.
TEST(BoardMonitor, SendsNoCommandBeforeTheFirstWholeLine) {
  const fs::path dir = scratch("monitor_gate");
  Pty pty;
  pty.holdRawSlave();
  pty.send("r:1.00\ty:0.9");
  int commands[2];
  ASSERT_EQ(::pipe(commands), 0);
  ASSERT_EQ(::write(commands[1], "k 2.4 0.9594\n", 13), 13);
  ::close(commands[1]);
  std::atomic<bool> wroteEarly{false};
  std::string received;
  std::thread board([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    pty.send("8\tu:1.00\r\n");
    pollfd fd{pty.master, POLLIN, 0};
    if (::poll(&fd, 1, 300) != 0) wroteEarly = true;
    pty.send("#boot lazo v=0.5 reset=external start=warm\r\nr:1.00\ty:1.00\tu:1.00\r\n");
    // The typed command, and the monitor's own "?" (the board's state, for the recording).
    for (int i = 0; i < 50 && std::count(received.begin(), received.end(), '\n') < 2; ++i) {
      if (::poll(&fd, 1, 20) <= 0) continue;
      char buf[64];
      const ssize_t n = ::read(pty.master, buf, sizeof buf);
      if (n > 0) received.append(buf, size_t(n));
    }
  });
  lazo::board::MonitorConfig config;
  config.port = pty.slave;
  config.csv = (dir / "m.csv").string();
  config.duration = 1.5;
  config.commandFd = commands[0];
  config.checked = false;
  config.status = lazo::board::MonitorConfig::Status::kOff;
  Recorder recorder(config.csv, lazo::board::rejectedPathFor(config.csv));
  const auto result = lazo::board::runMonitor(config, recorder);
  board.join();
  ::close(commands[0]);
  EXPECT_FALSE(wroteEarly) << "a command was written before the board's first whole line";
  EXPECT_TRUE(received == "k 2.4 0.9594\n?\n" || received == "?\nk 2.4 0.9594\n") << received;
  EXPECT_EQ(result.droppedAtOpen, 12u + 10u);
  EXPECT_EQ(recorder.telemetry().records.size(), 1u);
  EXPECT_TRUE(recorder.telemetry().rejected.empty());
  EXPECT_EQ(recorder.partialLines(), 0u);
}

// lazo doctor's first step on boards that do not run the lazo firmware: one that says nothing,
// one that prints other lines (another sketch), one with an older lazo: a finding each, with the
// `lazo flash --port P` to run, and nothing else asked.
TEST(BoardDoctor, ABoardWithoutTheLazoFirmwareGetsTheFlashCommand) {
  const auto firstFinding = [](const std::string& lines) {
    Pty pty;
    SerialPort port(pty.slave, 9600);
    lazo::board::BenchLink link(port, 0.5);
    std::atomic<bool> done{false};
    std::thread board([&] {
      for (int i = 0; i < 150 && !done && !lines.empty(); ++i) {
        pty.send(lines);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    lazo::board::DoctorRequest request;
    request.port = "/dev/ttyACM7";
    const auto r = lazo::board::runDoctor(link, request);
    done = true;
    board.join();
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.findings.size(), 1u);
    return r.findings.empty() ? std::string() : r.findings.front().text;
  };
  const std::string silent = firstFinding("");
  EXPECT_NE(silent.find("sent nothing within 2.5 s"), std::string::npos) << silent;
  EXPECT_NE(silent.find("flash it: lazo flash --port /dev/ttyACM7"), std::string::npos) << silent;
  const std::string other = firstFinding("Temperature: 21.5 C\r\n");
  EXPECT_NE(other.find("not as the lazo firmware (it sent 'Temperature: 21.5 C'"),
            std::string::npos)
      << other;
  EXPECT_NE(other.find("flash it: lazo flash --port /dev/ttyACM7"), std::string::npos) << other;
  const std::string older = firstFinding("#boot lazo v=0.3 reset=power-on start=cold\r\n");
  EXPECT_NE(older.find("runs lazo firmware v0.3, this lazo talks to v0.5: flash it: lazo flash "
                       "--port /dev/ttyACM7"),
            std::string::npos)
      << older;
}

// A board that answers with another firmware version's state is named, not waited for.
TEST(BoardBenchLink, NamesAnOlderFirmware) {
  Pty pty;
  SerialPort port(pty.slave, 9600);
  lazo::board::BenchLink link(port, 1.0);
  // v0.3 answered "?" with a "#boot" line, as a start: named by that line too.
  pty.send("#boot lazo v=0.3 reset=power-on start=cold\r\n");
  const std::string why = messageOf([&] { link.state(); });
  EXPECT_NE(why.find("runs lazo firmware v0.3, this lazo talks to v0.5"), std::string::npos) << why;
}

TEST(BoardSerialPort, ReadsAPtyAndSeesItVanish) {
  Pty pty;
  SerialPort port(pty.slave, 9600);
  const std::string line = "r:1.00\ty:0.98\tu:1.23\r\n";
  pty.send(line);
  std::string got, why;
  for (int i = 0; i < 50 && got.size() < line.size(); ++i) port.read(got, 100, &why);
  EXPECT_EQ(got, line);
  std::string none;
  EXPECT_EQ(port.read(none, 10), SerialPort::Status::kTimeout);
  // A second user of the port is told it is busy.
  EXPECT_NE(messageOf([&] { lazo::board::checkPortUsable(pty.slave); }).find("is busy"),
            std::string::npos);
  pty.hangUp();
  EXPECT_EQ(port.read(none, 1000, &why), SerialPort::Status::kVanished);
  EXPECT_FALSE(why.empty());
}

TEST(BoardSerialPort, ClearMessagesForWrongPorts) {
  const fs::path dir = scratch("ports");
  std::ofstream(dir / "ttyACM0") << "not a tty";
  EXPECT_NE(messageOf([&] {
              SerialPort p((dir / "ttyACM0").string(), 9600);
            }).find("is not a serial port (not a tty)"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { SerialPort p((dir / "ttyACM7").string(), 9600); }).find("no port"),
            std::string::npos);
  // A link to a pseudo-terminal that is gone (a `lazo hil --pty-link` whose run was killed).
  fs::remove(dir / "uno");
  fs::create_symlink("/dev/pts/lazo-gone", dir / "uno");
  EXPECT_NE(messageOf([&] {
              SerialPort p((dir / "uno").string(), 9600);
            }).find("the link points to /dev/pts/lazo-gone, which is gone"),
            std::string::npos);
  Pty pty;
  EXPECT_NE(messageOf([&] { SerialPort p(pty.slave, 1234); }).find("baud rate 1234"),
            std::string::npos);
  // Another program's lock (flock, as serial tools take it) makes the port busy.
  const int fd = ::open(pty.slave.c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_NE(messageOf([&] { SerialPort p(pty.slave, 9600); }).find("is busy"), std::string::npos);
  ::close(fd);
  EXPECT_NO_THROW(lazo::board::checkPortUsable(pty.slave));
}

TEST(BoardSerialPort, FindsLikelyPorts) {
  const fs::path dir = scratch("find");
  for (const char* name : {"ttyUSB0", "ttyACM1", "ttyACM0", "other"}) std::ofstream(dir / name);
  const std::vector<std::string> globs{(dir / "ttyACM*").string(), (dir / "ttyUSB*").string()};
  const auto ports = lazo::board::findPorts(globs);
  ASSERT_EQ(ports.size(), 3u);
  EXPECT_EQ(ports[0], (dir / "ttyACM0").string());
  EXPECT_EQ(ports[2], (dir / "ttyUSB0").string());
  std::string note;
  EXPECT_EQ(lazo::board::choosePort(globs, &note), ports[0]);
  EXPECT_NE(note.find("several ports"), std::string::npos);
  EXPECT_NE(messageOf([&] {
              lazo::board::choosePort({(dir / "nothing*").string()});
            }).find("no board found"),
            std::string::npos);
}

TEST(BoardFlash, AvrdudeCommandAndDiagnoses) {
  lazo::board::FlashConfig config;
  config.hex = "/tmp/x y/lazo.hex";
  const auto argv = lazo::board::avrdudeCommand(config, "/dev/ttyACM0");
  EXPECT_EQ(lazo::board::shellLine(argv),
            "avrdude -p m328p -c arduino -P /dev/ttyACM0 -b 115200 -D -U "
            "'flash:w:/tmp/x y/lazo.hex:i'");
  auto diagnose = [](const std::string& out) {
    return lazo::board::diagnoseAvrdude(out, 1, "/dev/ttyACM0");
  };
  EXPECT_NE(diagnose("avrdude: stk500_recv(): programmer is not responding\n"
                     "avrdude: stk500_getsync() attempt 10 of 10: not in sync: resp=0x00\n")
                .find("no answer from a bootloader"),
            std::string::npos);
  EXPECT_NE(diagnose("avrdude: ser_open(): can't open device \"/dev/ttyACM0\": Device or "
                     "resource busy\n")
                .find("busy"),
            std::string::npos);
  EXPECT_NE(diagnose("avrdude: ser_open(): can't open device \"/dev/ttyACM0\": Permission "
                     "denied\n")
                .find("dialout"),
            std::string::npos);
  EXPECT_NE(diagnose("avrdude: Expected signature for ATmega328P is 1E 95 0F\n")
                .find("not an ATmega328P"),
            std::string::npos);
  EXPECT_NE(diagnose("something odd\nthe last words\n\n").find("exit 1): the last words"),
            std::string::npos);
  for (const auto& out : {std::string("x"), std::string("not in sync")}) {
    EXPECT_EQ(diagnose(out).find('\n'), std::string::npos);  // one line
  }
}

// Each command the firmware acknowledges is answered, for the bench link, by the line the firmware
// sends for it (board::replyAnswers on the replies of the host-compiled firmware), so that the
// tags of firmware/core/reply_tags.hpp and the host's table of acknowledgements agree. Reference:
// the firmware's own replies, one command every 1.5 s of the board's time (a save at most once a
// second).
TEST(BenchLinkReplies, EveryAcknowledgementAnswersItsCommand) {
  const std::vector<std::string> commands = {
      "k 2.0000 0.95000", "aw clamp-state", "ctl pi", "sf 0 100", "ref 2.50", "half 5.0",
      "tm checked",       "tm plain",       "u 2.50", "auto",     "save",     "load",
      "defaults",         "clear"};
  lazo::test::HostApp host;
  for (size_t i = 0; i < commands.size(); ++i) host.board.send(1.0 + 1.5 * i, commands[i] + "\n");
  host.steps(int(10 * (1.5 * commands.size() + 2)));
  const auto replies = host.board.finishTelemetry().replies;
  for (size_t i = 0; i < commands.size(); ++i) {
    const double from = 1.0 + 1.5 * i, to = from + 1.5;
    std::string answer;
    for (const auto& r : replies) {
      if (r.t >= from && r.t < to && lazo::board::replyAnswers(commands[i], r.text))
        answer = r.text;
    }
    EXPECT_EQ(answer.rfind("#ok ", 0), 0u) << commands[i] << " was answered by '" << answer << "'";
  }
}
