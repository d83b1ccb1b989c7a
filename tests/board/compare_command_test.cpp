// `lazo compare` on logs of `lazo hil --pty` (the board) and of `lazo sim`, against their replay.
#include "tests/board/board_command_support.hpp"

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
