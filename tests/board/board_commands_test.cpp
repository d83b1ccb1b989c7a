// `lazo flash`, `lazo monitor` and `lazo compare` as a bench user runs them, without hardware:
// `lazo hil --pty` is the board (paced, a few simulated seconds), a shell script is avrdude.
// Counts of lines are compared with what the harness printed; wall times are never asserted.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>

#include <signal.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "tests/board/board_test_support.hpp"
#include "tests/support/wait_for_line.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "host/board/bench_link.hpp"
#include "host/board/serial_port.hpp"
#include "host/telemetry/csv.hpp"

#ifndef LAZO_BINARY
#error "LAZO_BINARY names the lazo executable"
#endif
#ifndef LAZO_FIRMWARE_HEX
#error "LAZO_FIRMWARE_HEX names the firmware image"
#endif

namespace fs = std::filesystem;
using lazo::board_test::Pty;
using lazo::board_test::slurp;

fs::path commandScratch(const std::string& name) {
  return lazo::board_test::scratch("lazo_board_cmd_", name);
}

namespace {

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

// Fails (not skips) when the build did not make what these tests run.
void requireBuild() {
  ASSERT_TRUE(fs::exists(LAZO_BINARY))
      << "the lazo binary " << LAZO_BINARY << " is missing: build the target lazo";
  ASSERT_TRUE(fs::exists(LAZO_FIRMWARE_HEX))
      << "the firmware " << LAZO_FIRMWARE_HEX << " is missing: build the target firmware_avr";
}

struct Result {
  int status = -1;
  std::string out, err;
};

int exitStatus(int s) {
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

// A lazo command running in the background, stdout read through a pipe, stderr to a file.
class Background {
 public:
  /// withPid: the first line of stdout is the command's process id (to signal it).
  explicit Background(const std::string& args, bool withPid = false) {
    static std::atomic<int> serial{0};  // the doctor cases start them from several threads
    err_ = fs::path(::testing::TempDir()) /
           ("lazo_board_cmd_stderr_" + std::to_string(::getpid()) + "_" + std::to_string(serial++));
    const std::string cmd = std::string(withPid ? "echo $$; exec " : "") + quote(LAZO_BINARY) +
                            " " + args + " 2>" + quote(err_.string());
    pipe_ = popen(cmd.c_str(), "r");
  }
  ~Background() {
    if (pipe_) finish();
  }
  std::string readLine() {
    char buf[512];
    if (!pipe_ || !std::fgets(buf, sizeof buf, pipe_)) return "";
    return buf;
  }
  /// The first line of its stderr so far that contains text, waiting for it.
  std::string waitForStderr(const std::string& text) { return lazo::test::waitForLine(err_, text); }
  Result finish() {
    Result r;
    char buf[4096];
    size_t n;
    while (pipe_ && (n = std::fread(buf, 1, sizeof buf, pipe_)) > 0) r.out.append(buf, n);
    r.status = pipe_ ? exitStatus(pclose(pipe_)) : -1;
    pipe_ = nullptr;
    r.err = slurp(err_);
    fs::remove(err_);
    return r;
  }

 private:
  FILE* pipe_ = nullptr;
  fs::path err_;
};

Result runLazo(const std::string& args) {
  return Background(args).finish();
}

void expectFailure(const std::string& args, const std::string& message) {
  const Result r = runLazo(args);
  EXPECT_NE(r.status, 0) << args;
  EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line:\n" << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
}

fs::path fakeAvrdude(const fs::path& dir, const std::string& output, int status) {
  const fs::path script = dir / "avrdude";
  std::ofstream(script) << "#!/bin/sh\nprintf '%s\\n' \"$@\" > '" << (dir / "args").string()
                        << "'\nprintf '" << output << "' >&2\nexit " << status << "\n";
  fs::permissions(script, fs::perms::owner_all);
  return script;
}

size_t nonCommentLines(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) n += !line.empty() && line[0] != '#';
  return n;
}

// `lazo hil --pty` and `lazo monitor` on it; returns both JSON reports.
struct PtyRun {
  nlohmann::json hil, monitor;
  Result hilResult, monitorResult;
};

PtyRun runOnPty(const fs::path& dir, const std::string& hilArgs, const std::string& monitorArgs) {
  PtyRun run;
  const std::string link = (dir / "uno").string();
  // --wait-client (here and below): a client that never opens the pty fails the test in a
  // minute instead of hanging it.
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                 " --no-compare --no-plot --json --csv " + quote((dir / "hil.csv").string()) +
                 " --lines " + quote((dir / "hil.txt").string()) + " " + hilArgs);
  // With --json the notice is on stderr, so that stdout is the report alone.
  const std::string first = hil.waitForStderr("pty: ");
  EXPECT_EQ(first.rfind("pty: /dev/", 0), 0u) << first;
  // The harness already runs; what it sends before the monitor opens waits in the pty.
  Background monitor("monitor --port " + quote(link) + " --csv " +
                     quote((dir / "monitor.csv").string()) + " --json --no-status --duration 60 " +
                     monitorArgs);
  run.hilResult = hil.finish();
  run.monitorResult = monitor.finish();
  EXPECT_EQ(run.hilResult.status, 0) << run.hilResult.err;
  EXPECT_EQ(run.monitorResult.status, 0) << run.monitorResult.err;
  run.hil = nlohmann::json::parse(run.hilResult.out, nullptr, false);
  run.monitor = nlohmann::json::parse(run.monitorResult.out, nullptr, false);
  EXPECT_FALSE(run.hil.is_discarded()) << run.hilResult.out;
  EXPECT_FALSE(run.monitor.is_discarded()) << run.monitorResult.out;
  return run;
}

}  // namespace

TEST(BoardCommands, Help) {
  requireBuild();
  for (const char* command : {"flash", "monitor", "compare", "doctor"}) {
    const Result r = runLazo(std::string(command) + " --help");
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_NE(r.out.find("--"), std::string::npos) << command;
  }
  EXPECT_NE(runLazo("hil --help").out.find("--inject-garbage"), std::string::npos);
}

TEST(BoardCommands, FlashDryRunPrintsTheAvrdudeCommand) {
  requireBuild();
  const Result r = runLazo("flash --dry-run --port /dev/ttyACM9 --hex " + quote(LAZO_FIRMWARE_HEX));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::string("avrdude -p m328p -c arduino -P /dev/ttyACM9 -b 115200 -D -U "
                               "flash:w:") +
                       LAZO_FIRMWARE_HEX + ":i\n");
}

// With no board to be found, a dry run still shows the command, for a board on PORT, and says
// why on stderr.
TEST(BoardCommands, FlashDryRunWithoutABoardShowsTheCommandForOne) {
  requireBuild();
  const Result r =
      runLazo("flash --dry-run --port-glob '/nonexistent/tty*' --hex " + quote(LAZO_FIRMWARE_HEX));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::string("avrdude -p m328p -c arduino -P PORT -b 115200 -D -U flash:w:") +
                       LAZO_FIRMWARE_HEX + ":i\n");
  EXPECT_NE(r.err.find("no board found"), std::string::npos) << r.err;
  EXPECT_NE(
      runLazo("flash --port-glob '/nonexistent/tty*' --hex " + quote(LAZO_FIRMWARE_HEX)).status, 0);
}

TEST(BoardCommands, FlashWithAFakeAvrdude) {
  requireBuild();
  const fs::path dir = commandScratch("flash");
  Pty pty;
  const std::string common = " --port " + pty.slave + " --hex " + quote(LAZO_FIRMWARE_HEX);
  const fs::path ok = fakeAvrdude(dir, "avrdude: 2030 bytes of flash verified\\n", 0);
  const Result r = runLazo("flash --avrdude " + quote(ok.string()) + common);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("flashed"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(dir / "args"), "-p\nm328p\n-c\narduino\n-P\n" + pty.slave +
                                     "\n-b\n115200\n-D\n-U\nflash:w:" + LAZO_FIRMWARE_HEX + ":i\n");

  const fs::path sync = fakeAvrdude(
      dir,
      "avrdude: stk500_recv(): programmer is not responding\\navrdude: stk500_getsync() "
      "attempt 10 of 10: not in sync: resp=0x00\\n",
      1);
  // The port here is a pty, as the simulated UNO's is: the message says what that means.
  expectFailure("flash --avrdude " + quote(sync.string()) + common,
                "no answer from a bootloader on " + pty.slave +
                    ", a pseudo-terminal: if it is the simulated UNO of `lazo hil --pty`");

  const fs::path odd = fakeAvrdude(dir, "avrdude: something unheard of\\n", 2);
  expectFailure("flash --avrdude " + quote(odd.string()) + common,
                "avrdude failed (exit 2): avrdude: something unheard of");

  // The port is held by another program (its flock): busy, and avrdude is not started.
  fs::remove(dir / "args");
  const int fd = ::open(pty.slave.c_str(), O_RDWR | O_NOCTTY);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  expectFailure("flash --avrdude " + quote(ok.string()) + common, "is busy");
  ::close(fd);
  EXPECT_FALSE(fs::exists(dir / "args"));
}

TEST(BoardCommands, FlashFailuresAreOneLine) {
  requireBuild();
  const fs::path dir = commandScratch("flash_bad");
  Pty pty;
  const std::string hex = " --hex " + quote(LAZO_FIRMWARE_HEX);
  expectFailure("flash --avrdude lazo-no-such-avrdude --port " + pty.slave + hex,
                "avrdude not found on PATH");
  expectFailure("flash --avrdude /no/such/avrdude --port " + pty.slave + hex,
                "is not an executable program");
  expectFailure("flash --port /dev/lazo-no-such-port" + hex, "no port /dev/lazo-no-such-port");
  std::ofstream(dir / "ttyACM0") << "a file";
  expectFailure("flash --port " + quote((dir / "ttyACM0").string()) + hex,
                "is not a serial port (not a tty)");
  expectFailure("flash --port-glob " + quote((dir / "ttyUSB*").string()) + hex, "no board found");
  expectFailure("flash --port " + pty.slave + " --hex " + quote((dir / "none.hex").string()),
                "none.hex: No such file");
  const Result unknown = runLazo("flash --bogus");
  EXPECT_NE(unknown.status, 0);
}

TEST(BoardCommands, MonitorAndCompareBadInput) {
  requireBuild();
  const fs::path dir = commandScratch("bad");
  std::ofstream(dir / "file") << "x";
  expectFailure("monitor --port " + quote((dir / "file").string()) + " --csv " +
                    quote((dir / "m.csv").string()),
                "is not a serial port");
  EXPECT_FALSE(fs::exists(dir / "m.csv.part"));
  // A failed start leaves an earlier log of the same name alone.
  std::ofstream(dir / "m.csv") << "t,r,y,u\n0,1,1,1\n";
  expectFailure("monitor --port " + quote((dir / "file").string()) + " --csv " +
                    quote((dir / "m.csv").string()),
                "is not a serial port");
  EXPECT_EQ(slurp(dir / "m.csv"), "t,r,y,u\n0,1,1,1\n");
  EXPECT_FALSE(fs::exists(dir / "m.rejected.txt"));
  Pty pty;
  expectFailure(
      "monitor --baud 1234 --port " + pty.slave + " --csv " + quote((dir / "m.csv").string()),
      "baud rate 1234");
  // A board that sends nothing (a pty no one writes to): a failure, and no CSV or plot of nothing
  // (an earlier CSV of that name stays).
  fs::remove(dir / "m.csv");
  expectFailure("monitor --no-status --duration 0.5 --port " + pty.slave + " --csv " +
                    quote((dir / "m.csv").string()) + " --plot " + quote((dir / "m.png").string()),
                "nothing parsed in 0 bytes: is the board running the lazo firmware, at 9600 "
                "baud? No CSV or plot written");
  EXPECT_FALSE(fs::exists(dir / "m.csv"));
  EXPECT_FALSE(fs::exists(dir / "m.csv.part"));
  EXPECT_FALSE(fs::exists(dir / "m.png"));
  expectFailure("monitor --reconnect --port " + quote((dir / "file").string()) + " --csv " +
                    quote((dir / "m.csv").string()),
                "is not a serial port");
  expectFailure("monitor --port-glob " + quote((dir / "tty*").string()) + " --csv " +
                    quote((dir / "m.csv").string()),
                "no board found");
  expectFailure("compare " + quote((dir / "none.csv").string()), "none.csv: No such file");
  std::ofstream(dir / "bad.csv") << "t,r,y,u\n0,1,2,3\n0.1,1,oops,3\n";
  expectFailure("compare " + quote((dir / "bad.csv").string()), "bad.csv:3: column 'y'");
  std::ofstream(dir / "one.csv") << "t,r,y,u\n0,1,2,3\n";
  expectFailure("compare " + quote((dir / "one.csv").string()), "at least two");
  expectFailure("compare --r1 -5 " + quote((dir / "one.csv").string()), "--r1: '-5' is outside");
  EXPECT_NE(runLazo("compare --timebase sometimes x.csv").status, 0);
  EXPECT_NE(runLazo("hil --pty --inject-garbage nonsense --duration 1").status, 0);
}

// Garbage and a reset injected through the pty side: the monitor's CSV holds exactly the lines
// the harness parsed, value for value, and its reject file exactly the malformed ones. (The
// garbage comes after the state the monitor asks for at its start, whose ten lines go out in
// the first second: a reply it splits is rejected by the monitor, in checked mode, and taken
// by the harness.)
TEST(BoardCommands, MonitorKeepsEveryLineThroughGarbageAndReset) {
  requireBuild();
  const fs::path dir = commandScratch("monitor");
  const PtyRun run = runOnPty(dir,
                              "--duration 4 --pace 10 --inject-garbage '1.55:\\x01gar\\xffbage\\n' "
                              "--inject-garbage '2.55:noise' --reset-at 3.03",
                              "");
  const size_t lines = run.hil["lines"], malformed = run.hil["lines_malformed"];
  EXPECT_GE(lines, 36u);
  EXPECT_GE(malformed, 2u);  // the garbage split line 15, the noise glued to a line
  EXPECT_EQ(run.monitor["lines"], lines);
  // A line the end of the run cuts is malformed for the harness, cut off for the monitor.
  EXPECT_EQ(
      run.monitor["lines_malformed"].get<size_t>() + run.monitor["lines_cut_off"].get<size_t>(),
      malformed);
  EXPECT_NE(run.monitor["ended"].get<std::string>().find("port closed"), std::string::npos);
  const auto harness = lazo::telemetry::readRecords((dir / "hil.csv").string());
  const auto logged = lazo::telemetry::readRecords((dir / "monitor.csv").string());
  ASSERT_EQ(logged.size(), lines);
  ASSERT_EQ(harness.size(), lines);
  for (size_t i = 0; i < lines; ++i) {
    EXPECT_EQ(logged[i].r, harness[i].r) << i;
    EXPECT_EQ(logged[i].y, harness[i].y) << i;
    EXPECT_EQ(logged[i].u, harness[i].u) << i;
  }
  EXPECT_FALSE(fs::exists(dir / "monitor.csv.part"));
  const std::string rejected = slurp(dir / "monitor.rejected.txt");
  EXPECT_EQ(nonCommentLines(rejected), malformed) << rejected;
  // The board's replies are kept there too, marked: the boot lines, twice (start and reset).
  EXPECT_NE(rejected.find("# reply"), std::string::npos) << rejected;
  EXPECT_NE(rejected.find("reset=external"), std::string::npos) << rejected;
  EXPECT_NE(rejected.find("\\x01gar\\xffbage"), std::string::npos) << rejected;
  // The board came back from the reset in plain lines: switched to checked ones again.
  size_t switches = 0;
  for (size_t at = rejected.find("\ttm checked"); at != std::string::npos;
       at = rejected.find("\ttm checked", at + 1)) {
    ++switches;
  }
  EXPECT_EQ(switches, 2u) << rejected;
  EXPECT_EQ(run.monitor["files"]["rejected"], (dir / "monitor.rejected.txt").string());

  // The line the garbage split was lost: the CSV's k skips its sample, as the harness's t does
  // (the monitor switched the board to checked lines after the first; after the reset they are
  // plain again and carry no sample number).
  int skipped = 0;
  for (size_t i = 1; i < lines && harness[i].t < 3.0; ++i) {
    const int64_t step = std::llround((harness[i].t - harness[i - 1].t) / 0.1);
    EXPECT_EQ(logged[i].sample - logged[i - 1].sample, step) << i;
    skipped += int(step - 1);
  }
  EXPECT_EQ(skipped, 1);

  // compare on the result: a paced log, so timed by its samples; runs and writes the overlay.
  const Result c = runLazo("compare " + quote((dir / "monitor.csv").string()) + " --json");
  ASSERT_EQ(c.status, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_EQ(j["timebase"], "samples");
  EXPECT_EQ(j["lines_measured"], lines);
  EXPECT_EQ(j["lines_matched"], lines);
  EXPECT_FALSE(j["edges"].empty());
  EXPECT_TRUE(fs::exists(dir / "monitor.compare.png"));
}

// A clean square-wave run through the pty against its replay: the same telemetry within one
// printed step (0.01 V) per line and per edge, host-native and simavr.
TEST(BoardCommands, CompareAPtyRunWithItsReplay) {
  requireBuild();
  const fs::path dir = commandScratch("compare");
  // --plain: the harness stamps each line when its last byte leaves, so the longer checked lines
  // the monitor would switch to after the first line would move the later edges by 14 ms.
  const PtyRun run =
      runOnPty(dir, "--duration 13 --pace 25", "--plain --plot " + quote((dir / "m.png").string()));
  const size_t lines = run.hil["lines"];
  EXPECT_EQ(lines, 130u);
  EXPECT_EQ(run.monitor["lines"], lines);
  EXPECT_EQ(run.monitor["lines_malformed"], 0);
  EXPECT_TRUE(fs::exists(dir / "m.png"));
  // Paced 25x, the lines arrive 4 ms apart: the monitor's metrics go on the board's sample time
  // (auto timebase), so its edges are the harness's own, to the sample (1 ms: the harness stamps
  // a line when its last byte leaves the UART, a few hundred microseconds after the sample).
  EXPECT_EQ(run.monitor["timebase"], "samples");
  // The board's state at its start names the law it runs, in the report and the plot's title.
  EXPECT_EQ(run.monitor["controller"], "loop ctl=pi lim=0..255; pi k=1.5995 z=0.95943 aw=none");
  // And the supply it measured: 5.00 V is bandgap code floor(1100 x 1023 / 5000) = 225 in simavr,
  // 1.1 V x 1024 / 225 = 5.006 V, printed 5.01.
  EXPECT_EQ(run.monitor["vcc"], 5.01);
  // hil's own edges are on the plant's samples; the engine on its lines is the monitor's basis.
  const auto& hilEdges = run.hil["telemetry_edges"];
  ASSERT_EQ(run.monitor["edges"].size(), hilEdges.size());
  for (size_t i = 0; i < hilEdges.size(); ++i) {
    const auto& m = run.monitor["edges"][i];
    const auto& h = hilEdges[i];
    EXPECT_NEAR(m["t"].get<double>() - run.monitor["edges"][0]["t"].get<double>(),
                h["t"].get<double>() - hilEdges[0]["t"].get<double>(), 1e-3)
        << i;
    ASSERT_EQ(m["settling_time"].is_null(), h["settling_time"].is_null()) << i;
    if (!h["settling_time"].is_null()) {
      EXPECT_NEAR(m["settling_time"].get<double>(), h["settling_time"].get<double>(), 1e-3) << i;
    }
    EXPECT_EQ(m["final_value"], h["final_value"]) << i;
  }
  for (const char* how : {"", " --hil"}) {
    // (The overlay plot is made in the test above: matplotlib is the slow part.)
    const Result c = runLazo("compare " + quote((dir / "monitor.csv").string()) +
                             " --timebase samples --json --no-plot" + how);
    ASSERT_EQ(c.status, 0) << how << c.err;
    const auto j = nlohmann::json::parse(c.out);
    EXPECT_EQ(j["simulation"], *how ? "simavr" : "host-native");
    EXPECT_EQ(j["lines_matched"], lines);
    EXPECT_LE(j["max_output_difference"].get<double>(), 0.0101) << how;
    ASSERT_EQ(j["edges"].size(), 3u) << how;  // start, 3.5 -> 1 V at 6 s, 1 -> 3.5 V at 12 s
    for (const auto& e : j["edges"]) {
      EXPECT_LE(std::fabs(e["difference"]["final_value"].get<double>()), 0.0101) << e.dump();
    }
    EXPECT_NEAR(j["edges"][1]["measured"]["t"].get<double>(), 6.0, 1e-9);
    EXPECT_EQ(j["plot"], "");
  }
}

// A log that begins while the board runs (a monitor started late; the simulated UNO is not reset
// when its port opens) is not a cold start: compare says so and matches the lines from its first
// edge on. Reference: the host-native run's own CSV, which compares to 0 V, and its tail from
// 7.1 s (mid-edge), whose second line already differs from a start at rest.
TEST(BoardCommands, CompareSaysWhenALogBeginsMidRun) {
  requireBuild();
  const fs::path dir = commandScratch("midrun");
  const fs::path full = dir / "full.csv", tail = dir / "tail.csv";
  ASSERT_EQ(runLazo("sim --duration 24 --no-plot --csv " + quote(full.string())).status, 0);
  {
    std::ifstream in(full);
    std::ofstream out(tail);
    std::string line;
    for (int n = 0; std::getline(in, line); ++n) {
      if (n == 0 || n > 71) out << line << "\n";
    }
  }
  const auto compare = [](const fs::path& log, const std::string& extra) {
    const Result r = runLazo("compare --json --no-plot " + quote(log.string()) + extra);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const std::string imageNote = "the controller simulated is the image's";
  const auto whole = compare(full, "");
  EXPECT_EQ(whole["rms_output_difference"].get<double>(), 0.0);
  EXPECT_EQ(whole["matched_from"].get<double>(), whole["edges"][0]["measured"]["t"].get<double>());
  ASSERT_EQ(whole["notes"].size(), 1u);
  EXPECT_EQ(whole["notes"][0].get<std::string>().rfind(imageNote, 0), 0u);

  const auto late = compare(tail, " --gain 1.5995");  // a controller given: no note of it
  ASSERT_EQ(late["notes"].size(), 1u) << late["notes"].dump();
  const std::string note = late["notes"][0];
  EXPECT_NE(note.find("the board was running before the log began"), std::string::npos) << note;
  // The tail's first edge after its start: 1 -> 3.5 V at 12 s, 4.9 s after its first line.
  EXPECT_NEAR(late["matched_from"].get<double>() - late["edges"][0]["measured"]["t"].get<double>(),
              4.9, 1e-6);
  EXPECT_LT(late["lines_matched"].get<int>(), 170);
}

// A recording knows its controller: the board runs the state feedback (saved in its EEPROM, so
// the image's default PI is not what it runs); the monitor asks `?`, writes the law into the
// CSV's header, and `lazo compare` without controller flags simulates it: within the noise.
// Reference: the same compare with the PI named (what compare did before) is far off. The monitor
// is the board's first client, so the log starts at the board's start, where a cold start of the
// simulation is comparable (a board tuned by a client before the monitor is mid-way through its
// square wave when the log starts, at a phase set by wall-clock time).
TEST(BoardCommands, CompareTakesTheControllerFromTheRecording) {
  requireBuild();
  const fs::path dir = commandScratch("recorded_sf");
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                 " --controller state-feedback --duration 45 --pace 20 --no-compare --no-plot "
                 "--json --csv " +
                 quote((dir / "hil.csv").string()));
  hil.waitForStderr("pty: ");
  const fs::path csv = dir / "monitor.csv";
  const Result m = runLazo("monitor --port " + quote(link) + " --csv " + quote(csv.string()) +
                           " --json --no-status --duration 60");
  hil.finish();
  ASSERT_EQ(m.status, 0) << m.err;
  const auto j = nlohmann::json::parse(m.out);
  ASSERT_GE(j["controllers"].size(), 1u) << m.out;
  EXPECT_EQ(j["controllers"][0]["law"], "state-feedback");
  EXPECT_EQ(j["controllers"][0]["gain"], 1.5995);  // the image's PI, under the state feedback
  const std::string text = slurp(csv);
  EXPECT_EQ(text.rfind("# controller t=", 0), 0u) << text.substr(0, 200);
  EXPECT_NE(text.find(" ctl=state-feedback k=1.5995 z=0.95943 aw=none sf_crc="), std::string::npos);

  const auto compare = [&](const std::string& extra) {
    const Result c = runLazo("compare " + quote(csv.string()) + " --json --no-plot" + extra);
    EXPECT_EQ(c.status, 0) << c.err;
    return nlohmann::json::parse(c.out);
  };
  const auto recorded = compare("");
  EXPECT_GT(recorded["lines_matched"].get<int>(), 100);
  EXPECT_LT(recorded["rms_output_difference"].get<double>(), 0.02) << recorded.dump(1);
  ASSERT_GE(recorded["notes"].size(), 1u);
  EXPECT_NE(recorded["notes"].dump().find("the one the board said it ran"), std::string::npos);
  const auto pi = compare(" --controller pi");
  // 0.083 V on this log (the PI's edges are slower, its falling ones never settle): over twice
  // the bound above.
  EXPECT_GT(pi["rms_output_difference"].get<double>(), 0.05) << pi.dump(1);
}

// A dashboard that cannot listen (the port is taken) fails before it writes its CSV.
TEST(BoardCommands, ADashboardOnATakenPortWritesNothing) {
  requireBuild();
  const fs::path dir = commandScratch("dashboard_port");
  const int taken = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(taken, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  ASSERT_EQ(::bind(taken, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(taken, 1), 0);
  ASSERT_EQ(::getsockname(taken, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::string port = std::to_string(ntohs(address.sin_port));
  const Result r = runLazo("dashboard --sim --listen 127.0.0.1:" + port + " --csv " +
                           quote((dir / "d.csv").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("lazo: cannot listen on 127.0.0.1:" + port), std::string::npos) << r.err;
  ::close(taken);
  EXPECT_FALSE(fs::exists(dir / "d.csv"));
}

// Unplugged and plugged in again (two harness runs on the same link): with --reconnect the
// monitor waits for the port, also before the first run, and loses no line.
// lazo tune without --save says, once it succeeded, what undoes its settings (a power cycle);
// with --save it does not.
TEST(BoardCommands, TuneWithoutSaveSaysWhatUndoesIt) {
  requireBuild();
  const fs::path dir = commandScratch("tune_note");
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                 " --duration 60 --pace 20 --no-compare --no-plot --json --csv " +
                 quote((dir / "hil.csv").string()));
  hil.waitForStderr("pty: ");
  const Result unsaved = runLazo("tune --port " + quote(link) + " --gain 2.4 --zero 0.9594");
  const Result saved = runLazo("tune --port " + quote(link) + " --gain 2.2 --save");
  hil.finish();
  ASSERT_EQ(unsaved.status, 0) << unsaved.err;
  EXPECT_EQ(unsaved.err,
            "lazo: note: not saved: the board keeps these settings over a reset (as when a program "
            "opens its port) but a power cycle starts it from the settings saved in its EEPROM; "
            "--save keeps them\n");
  EXPECT_NE(unsaved.out.find("PI K = 2.4000"), std::string::npos) << unsaved.out;
  ASSERT_EQ(saved.status, 0) << saved.err;
  EXPECT_EQ(saved.err, "");
  EXPECT_NE(saved.out.find("saved: #ok save"), std::string::npos) << saved.out;
}

// A state-feedback record sends the state feedback alone: a student's saved PI (K 2.2) stays,
// live and saved, and tune says what it left. Read back with `?` after `load` (the EEPROM's).
TEST(BoardCommands, TuneWithAStateFeedbackRecordLeavesTheSavedPi) {
  requireBuild();
  const fs::path dir = commandScratch("tune_sf");
  const fs::path sf = dir / "sf.json";
  const Result design = runLazo("design --controller state-feedback --json");
  ASSERT_EQ(design.status, 0) << design.err;
  std::ofstream(sf) << design.out;
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                     " --duration 300 --pace 20 --no-compare --no-plot --json --csv " +
                     quote((dir / "hil.csv").string()),
                 true);
  const int hilPid = std::stoi(hil.readLine());
  hil.waitForStderr("pty: ");
  const Result pi = runLazo("tune --port " + quote(link) + " --gain 2.2 --zero 0.95 --save");
  ASSERT_EQ(pi.status, 0) << pi.err;
  const Result tuned =
      runLazo("tune --port " + quote(link) + " --settings " + quote(sf.string()) + " --save");
  ASSERT_EQ(tuned.status, 0) << tuned.err;
  EXPECT_NE(tuned.out.find("anti-windup none): " + sf.string() + " names the state feedback"),
            std::string::npos)
      << tuned.out;
  EXPECT_EQ(tuned.out.find("> k "), std::string::npos) << tuned.out;
  lazo::board::BoardState saved;
  {
    lazo::board::SerialPort port(link, 9600);
    lazo::board::BenchLink bench(port, 5);
    bench.waitForBoard();
    bench.command("load");
    saved = bench.state();
  }
  ::kill(hilPid, SIGTERM);  // the run need not go on
  hil.finish();
  // K 2.2 z0 0.95 as the board holds them: g0 = round(2.2 x 255 x 32768 / 1023) = 17970,
  // g1 = -round(0.95 g0); reported K = g0 x 1023 / (255 x 32768), z0 = -g1 / g0.
  const double g0 = std::round(2.2 * 255 * 32768 / 1023), g1 = -std::round(0.95 * g0);
  char k[16], z[16];
  std::snprintf(k, sizeof k, "%.4f", g0 * 1023 / (255 * 32768.0));
  std::snprintf(z, sizeof z, "%.5f", -g1 / g0);
  EXPECT_EQ(saved.at("pi", "k"), k);
  EXPECT_EQ(saved.at("pi", "z"), z);
  EXPECT_NE(tuned.out.find(std::string("the board's PI (K = ") + k + ", z0 = " + z),
            std::string::npos);
  EXPECT_EQ(saved.at("loop", "ctl"), "state-feedback");
}

// lazo doctor on the simulated UNO with the lab's parts and 2 LSB of ADC noise: every finding
// ok, the board left as it was found, the loop open at most 10 s of the board's time (at --pace
// 10: a host's delay counts ten times); its run time printed.
TEST(BoardCommands, DoctorAllWellOnTheSimulatedBoard) {
  requireBuild();
  const fs::path dir = commandScratch("doctor");
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                 " --duration 40 --pace 10 --adc-noise 2 --no-compare --no-plot --json --csv " +
                 quote((dir / "hil.csv").string()));
  hil.waitForStderr("pty: ");
  const Result r = runLazo("doctor --port " + quote(link) + " --json");
  hil.finish();
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const auto& f : j["findings"]) EXPECT_EQ(f["level"], "ok") << f.dump();
  EXPECT_EQ(j["firmware"], "0.5");
  EXPECT_LE(j["plant"]["open_loop_seconds"].get<double>(), 10.0);
  EXPECT_NEAR(j["plant"]["ladder"]["K"].get<double>(), 1.0, 0.05);
  EXPECT_EQ(j["restored"], nlohmann::json::array({"auto", "ref switch"}));
  EXPECT_NE(r.err.find("1/5 firmware"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("5/5"), std::string::npos) << r.err;
  std::printf(
      "[ doctor ] all well on the lab's parts: %.1f s of the board's samples, %.2f s wall "
      "at --pace 10\n",
      j["board_seconds"].get<double>(), j["seconds"].get<double>());
}

// lazo doctor on `lazo hil --pty --pace 20` with these options (the board resets when the doctor
// opens the pty, behind the real bootloader): its exit status, JSON report and stderr.
struct DoctorRun {
  int status = -1;
  nlohmann::json report;
  std::string err;
};

DoctorRun doctorOnSim(const std::string& name, const std::string& hilArgs) {
  const fs::path dir = commandScratch("doctor_" + name);
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                 " --duration 40 --pace 20 --no-compare --no-plot --json --csv " +
                 quote((dir / "hil.csv").string()) + " " + hilArgs);
  hil.waitForStderr("pty: ");
  const Result r = runLazo("doctor --port " + quote(link) + " --json");
  const Result h = hil.finish();
  EXPECT_EQ(h.status, 0) << h.err;
  DoctorRun run;
  run.status = r.status;
  run.err = r.err;
  run.report = nlohmann::json::parse(r.out, nullptr, false);
  EXPECT_FALSE(run.report.is_discarded()) << r.out << r.err;
  return run;
}

// doctorOnSim for each (name, hil options), all at once: each is a paced simulation (--pace 20)
// and a doctor that mostly wait on it, a few seconds of wall time and a few % of a core each;
// one after the other they took 17-21 s. The runs in the order given.
std::vector<DoctorRun> doctorsOnSim(const std::vector<std::pair<std::string, std::string>>& cases) {
  std::vector<std::future<DoctorRun>> pending;
  for (const auto& [name, hilArgs] : cases) {
    pending.push_back(std::async(std::launch::async, doctorOnSim, name, hilArgs));
  }
  std::vector<DoctorRun> runs;
  for (auto& p : pending) runs.push_back(p.get());
  return runs;
}

// The problems a report names, "step: text" each.
std::vector<std::string> problems(const DoctorRun& run) {
  std::vector<std::string> out;
  if (run.report.is_discarded()) return out;
  for (const auto& f : run.report["findings"]) {
    if (f["level"] == "problem")
      out.push_back(f["step"].get<std::string>() + ": " + f["text"].get<std::string>());
  }
  return out;
}

// No false alarm: the lab's parts and two other ladders, USB's lowest and highest Vcc, each with
// 2 LSB of ADC noise: exit 0, no problem, Vcc as simulated.
TEST(BoardCommands, DoctorAllWellOnLaddersAndSupplies) {
  requireBuild();
  std::vector<std::pair<std::string, std::string>> cases = {
      {"lab", ""},
      {"ladder_4k7", "--r1 4700 --c1 220e-6 --r2 10000 --c2 100e-6"},
      {"ladder_22k", "--r1 22000 --c1 100e-6 --r2 22000 --c2 100e-6"},
      {"vcc_4v75", "--vcc 4.75"},
      {"vcc_5v25", "--vcc 5.25"}};
  for (auto& c : cases) c.second += " --adc-noise 2";
  const std::vector<DoctorRun> runs = doctorsOnSim(cases);
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string& name = cases[i].first;
    const DoctorRun& run = runs[i];
    EXPECT_EQ(run.status, 0) << name << "\n" << run.report.dump(2) << run.err;
    EXPECT_TRUE(problems(run).empty()) << name << ": " << run.report.dump(2);
    if (name.rfind("vcc_", 0) == 0 && run.report.contains("vcc")) {
      EXPECT_NEAR(run.report["vcc"].get<double>(), name == "vcc_4v75" ? 4.75 : 5.25, 0.03) << name;
    }
    if (run.report.contains("seconds")) {
      std::printf(
          "[ doctor ] %-10s exit %d: %.1f s of the board's samples, %.2f s wall at "
          "--pace 20\n",
          name.c_str(), run.status, run.report["board_seconds"].get<double>(),
          run.report["seconds"].get<double>());
    }
  }
}

// A board found in manual mode at 2 V on a fixed 2.5 V reference (sent by the harness before
// the doctor asks) is left so: the open loop ends with `u 2.00`, then `ref 2.50`, and the state
// read at the end matches the one found (else a "restore" finding).
TEST(BoardCommands, DoctorLeavesAManualBoardAsItFoundIt) {
  requireBuild();
  const DoctorRun run = doctorOnSim("manual", "--send '1.8:u 2.00\\n' --send '1.9:ref 2.5\\n'");
  EXPECT_EQ(run.status, 0) << run.report.dump(2) << run.err;
  EXPECT_EQ(run.report["restored"], nlohmann::json::array({"u 2.00", "ref 2.50"}))
      << run.report.dump(2);
  EXPECT_TRUE(problems(run).empty()) << run.report.dump(2);
}

// Each miswiring of `lazo hil --wiring` named by the right finding, exit 1.
TEST(BoardCommands, DoctorNamesEachWiringFault) {
  requireBuild();
  const std::pair<std::string, std::string> cases[] = {
      {"a2-open", "plant: A2 does not follow the output"},
      {"pwm-unconnected", "plant: A2 does not follow the output"},
      {"a2-on-c1", "plant: A2 jumps"},
      {"c2-missing", "C2 is missing"},
      {"c1-missing", "C1 is missing"},
      {"switch-floating", "switch: the switch on pin 7 changed"}};
  std::vector<std::pair<std::string, std::string>> wirings;
  for (const auto& [wiring, expected] : cases) wirings.push_back({wiring, "--wiring " + wiring});
  const std::vector<DoctorRun> runs = doctorsOnSim(wirings);
  for (size_t i = 0; i < std::size(cases); ++i) {
    const auto& [wiring, expected] = cases[i];
    const DoctorRun& run = runs[i];
    EXPECT_EQ(run.status, 1) << wiring << "\n" << run.err;
    const auto found = problems(run);
    bool named = false;
    for (const auto& p : found) named = named || p.find(expected) != std::string::npos;
    EXPECT_TRUE(named) << wiring << ": expected '" << expected << "' in\n" << run.report.dump(2);
    for (const auto& p : found)
      std::printf("[ doctor ] --wiring %s: %s\n", wiring.c_str(), p.c_str());
  }
}

TEST(BoardCommands, MonitorReconnects) {
  requireBuild();
  const fs::path dir = commandScratch("reconnect");
  const std::string link = (dir / "uno").string();
  Background monitor("monitor --reconnect --port " + quote(link) + " --csv " +
                     quote((dir / "monitor.csv").string()) +
                     " --json --no-status --duration 60 --lines 40");
  size_t total = 0;
  for (int k = 0; k < 2; ++k) {
    const Result hil = runLazo("hil --pty --wait-client 60 --pty-link " + quote(link) +
                               " --duration 2 --pace 5 --no-compare --no-plot --json --csv " +
                               quote((dir / "hil.csv").string()) + " --lines " +
                               quote((dir / "hil.txt").string()));
    ASSERT_EQ(hil.status, 0) << hil.err;
    total += nlohmann::json::parse(hil.out.substr(hil.out.find('{')))["lines"].get<size_t>();
  }
  const Result m = monitor.finish();
  ASSERT_EQ(m.status, 0) << m.err;
  const auto j = nlohmann::json::parse(m.out);
  EXPECT_EQ(total, 40u);
  EXPECT_EQ(j["lines"], total);
  EXPECT_EQ(j["lines_malformed"], 0);
  EXPECT_EQ(j["ended"], "lines");
  EXPECT_EQ(j["reconnects"], 1);
  EXPECT_NE(m.err.find("vanished"), std::string::npos) << m.err;
}

// Ctrl-C, SIGTERM or a closed terminal (SIGHUP): the CSV is complete (every line the harness
// sent), the journal and every temporary gone, metrics printed, exit 0.
void monitorStopsCleanlyOn(int signal, const std::string& name) {
  requireBuild();
  const fs::path dir = commandScratch("signal_" + name);
  const std::string link = (dir / "uno").string();
  // --reconnect keeps the monitor waiting after the run, until the signal.
  Background monitor("monitor --reconnect --port " + quote(link) + " --csv " +
                         quote((dir / "monitor.csv").string()) + " --no-status --duration 60",
                     true);
  const int pid = std::stoi(monitor.readLine());
  const Result hil =
      runLazo("hil --pty --wait-client 60 --pty-link " + quote(link) +
              " --duration 2 --pace 5 --no-compare --no-plot --json --csv " +
              quote((dir / "hil.csv").string()) + " --lines " + quote((dir / "hil.txt").string()));
  ASSERT_EQ(hil.status, 0) << hil.err;
  const size_t lines =
      nlohmann::json::parse(hil.out.substr(hil.out.find('{')))["lines"].get<size_t>();
  ASSERT_EQ(::kill(pid, signal), 0);
  const Result m = monitor.finish();
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_NE(m.out.find("ended: interrupted by " + name), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("Edges"), std::string::npos) << m.out;
  EXPECT_EQ(lazo::telemetry::readRecords((dir / "monitor.csv").string()).size(), lines);
  // Only the outputs: no journal (.part), no private folder of a temporary.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  const std::vector<std::string> outputs = {"hil.csv", "hil.txt", "monitor.csv",
                                            "monitor.rejected.txt"};
  EXPECT_EQ(left, outputs);
}

TEST(BoardCommands, MonitorStopsCleanlyOnCtrlC) {
  monitorStopsCleanlyOn(SIGINT, "SIGINT");
}

TEST(BoardCommands, MonitorStopsCleanlyOnSighup) {
  monitorStopsCleanlyOn(SIGHUP, "SIGHUP");
}

// Issue 25: on a slow ladder (R1 = R2 = 22k, C1 = C2 = 100u: time constants 5.76 and 0.84 s),
// the step test started while the closed loop drives y up the square wave's first edge: the
// hold at 1 V begins far from rest and lasts until the output is still relative to the plant
// (what is left to move below 0.1 % of the step), and y at the step is at rest; the poles Chen's
// fit then finds against the ladder's closed form.
TEST(BoardCommands, StepTestWaitsForStillnessOnASlowLadder) {
  requireBuild();
  const double r1 = 22e3, r2 = 22e3, c1 = 100e-6, c2 = 100e-6;
  // The ladder's closed form: den = R1C1R2C2 s^2 + (R1C1 + R1C2 + R2C2) s + 1.
  const double a2 = r1 * c1 * r2 * c2, a1 = r1 * c1 + r1 * c2 + r2 * c2;
  const double disc = std::sqrt(a1 * a1 - 4 * a2);
  const double truth[2] = {(-a1 + disc) / (2 * a2), (-a1 - disc) / (2 * a2)};
  const fs::path dir = commandScratch("step_slow");
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                     " --duration 600 --pace 20 --no-compare --no-plot --json --r1 22e3 --r2 22e3 "
                     "--c1 100e-6 --c2 100e-6 --csv " +
                     quote((dir / "hil.csv").string()),
                 true);
  const int hilPid = std::stoi(hil.readLine());
  hil.waitForStderr("pty: ");
  {
    // 4 s of the closed loop from rest: y on its way up to 3.5 V.
    lazo::board::SerialPort port(link, 9600);
    lazo::board::BenchLink bench(port, 10);
    bench.waitForBoard();
    bench.collect(40);
  }
  const fs::path model = dir / "step.json";
  const Result r = runLazo("step-test --port " + quote(link) +
                           " --from 1 --to 4 --record 60 --max-hold 200 --timeout 10 --output " +
                           quote(model.string()) + " --json");
  ::kill(hilPid, SIGTERM);
  hil.finish();
  ASSERT_EQ(r.status, 0) << r.err;
  const auto st = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(st.is_discarded()) << r.out;
  const auto& still = st["step"]["hold_stillness"];
  const double slow = st["model"]["poles"][0], fast = st["model"]["poles"][1];
  std::printf(
      "[ step-test ] slow ladder: held %.1f s until still (%.2f mV left in a time constant of "
      "%.2f s, %s); poles %.4f, %.4f 1/s, the ladder's %.4f, %.4f (%+.2f %%, %+.2f %%)\n",
      double(st["step"]["hold"]), 1e3 * double(still["left_to_move"]),
      double(still["time_constant"]),
      still["time_constant_estimated"].get<bool>() ? "estimated" : "the time held", slow, fast,
      truth[0], truth[1], 100 * (slow / truth[0] - 1), 100 * (fast / truth[1] - 1));
  EXPECT_LE(double(still["left_to_move"]), 0.001 * 3 + 1e-9);
  // Independent of the rule's own estimate: y at the step is the ladder's rest at u = 1 V (DC
  // gain 1; PWM count 51, whose duty is 52/256: 1.0156 V) within one telemetry step and 0.1 % of
  // the step.
  EXPECT_NEAR(double(st["step"]["y0"]), 52 / 256.0 * 5, 0.0101 + 0.003);
  // The slow pole within 2 % of the closed form; the fast one within 6 %: Chen's three points on
  // the 10-mV telemetry (its error here, -5.0 %, is the fit's with the hold at rest).
  EXPECT_NEAR(slow / truth[0], 1.0, 0.02) << "slow pole " << slow << " vs " << truth[0];
  EXPECT_NEAR(fast / truth[1], 1.0, 0.06) << "fast pole " << fast << " vs " << truth[1];
}
