// `lazo tune` on the simulated UNO of `lazo hil --pty`.
#include "tests/board/board_command_support.hpp"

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
  // No --half-period: the board's own (the lab's 6 s) is named as kept, not an empty "as sent".
  EXPECT_NE(unsaved.out.find("square wave's half period 6.0 s (not sent: as it was)"),
            std::string::npos)
      << unsaved.out;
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
