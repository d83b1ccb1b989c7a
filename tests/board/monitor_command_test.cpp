// `lazo monitor` as a bench user runs it, without hardware: `lazo hil --pty` is the board (paced,
// a few simulated seconds); and the board commands' help and bad input. Counts of lines are
// compared with what the harness printed; wall times are never asserted.
#include "tests/board/board_command_support.hpp"

TEST(BoardCommands, Help) {
  requireBuild();
  for (const char* command : {"flash", "monitor", "compare", "doctor"}) {
    const Result r = runLazo(std::string(command) + " --help");
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_NE(r.out.find("--"), std::string::npos) << command;
  }
  EXPECT_NE(runLazo("hil --help").out.find("--inject-garbage"), std::string::npos);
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

// Unplugged and plugged in again (two harness runs on the same link): with --reconnect the
// monitor waits for the port, also before the first run, and loses no line.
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
