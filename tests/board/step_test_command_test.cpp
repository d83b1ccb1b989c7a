// `lazo step-test` on the simulated UNO of `lazo hil --pty`.
#include "tests/board/board_command_support.hpp"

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
