// `lazo model --time-optimal` and `lazo design --controller state-feedback` as a user runs them:
// the reference numbers in the JSON, the record's fields and their identities, bad
// input giving one clear line and a non-zero exit.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/lazo_command.hpp"

namespace {

using Result = lazo::test::CommandResult;
using lazo::test::expectLazoFailure;
using lazo::test::lazoJson;
using lazo::test::runLazo;

TEST(ControlCommand, TimeOptimalReferenceNumbers) {
  // reference-numbers.md, "Control under the 0..5 V limit": 2.69, 3.43, 3.24, 1.01 s.
  const auto j = lazoJson("model --time-optimal");
  ASSERT_EQ(j["edges"].size(), 4u);
  const double expected[][3] = {{1, 3.5, 2.69}, {3.5, 1, 3.43}, {0, 3.5, 3.24}, {0, 1, 1.01}};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(j["edges"][i]["from"].get<double>(), expected[i][0]);
    EXPECT_EQ(j["edges"][i]["to"].get<double>(), expected[i][1]);
    EXPECT_NEAR(j["edges"][i]["bound_s"].get<double>(), expected[i][2], 0.02);
  }
  // All parts +20 %, the slowest corner: rising 3.87 s.
  const auto slow = lazoJson(
      "model --time-optimal --edge 1:3.5 --r1 11952 --r2 11832 --c1 113.4e-6 --c2 113.64e-6");
  EXPECT_NEAR(slow["edges"][0]["bound_s"].get<double>(), 3.87, 0.02);
  const Result text = runLazo("model --time-optimal --edge 3.5:1");
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("3.43 s"), std::string::npos) << text.out;
}

// Both controllers' margins in `lazo design`'s JSON and text; the figures themselves are checked
// against independent computations in tests/control/loop_margins_test.cpp.
TEST(ControlCommand, DesignPrintsTheSampledLoopsMargins) {
  const auto sf = lazoJson("design --controller state-feedback");
  const auto& m = sf["loop_margins"];
  EXPECT_NEAR(m["nominal"]["phase_margin_deg"].get<double>(), 73.2, 0.06);
  EXPECT_NEAR(m["worst_corner"]["delay_margin_s"].get<double>(), 0.122, 0.0006);
  EXPECT_NEAR(m["actuation_delay_s"].get<double>(), 0.001032, 1e-9);
  ASSERT_EQ(m["shortfalls"].size(), 1u);
  EXPECT_EQ(m["shortfalls"][0], "delay margin 122 ms < 2 samples (200 ms)");
  const Result text = runLazo("design --controller state-feedback");
  EXPECT_NE(text.out.find("BELOW the floor of 45 deg, 6 dB, 2 samples of delay (at a corner): "
                          "delay margin 122 ms"),
            std::string::npos)
      << text.out;
  const auto pi = lazoJson("design");
  EXPECT_GT(pi["loop_margins"]["worst_corner"]["phase_margin_deg"].get<double>(), 45);
  EXPECT_TRUE(pi["loop_margins"]["shortfalls"].empty());
  // A PI gain far above the design's: the floor is named.
  const auto hot = lazoJson("design --gain 12");
  EXPECT_FALSE(hot["loop_margins"]["shortfalls"].empty());
}

TEST(ControlCommand, StateFeedbackRecord) {
  const auto j = lazoJson("design --controller state-feedback");
  EXPECT_EQ(j["controller"], "state-feedback");
  EXPECT_EQ(j["ts"].get<double>(), 0.1);
  EXPECT_EQ(j["u_min"].get<double>(), 0);
  EXPECT_EQ(j["u_max"].get<double>(), 5);
  ASSERT_EQ(j["a"].size(), 2u);
  ASSERT_EQ(j["a"][0].size(), 2u);
  ASSERT_EQ(j["b"].size(), 2u);
  ASSERT_EQ(j["m"].size(), 3u);
  ASSERT_EQ(j["k"].size(), 2u);
  for (const char* key : {"plant", "weights", "predictions", "poles", "ranges", "p_row"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // The identities the firmware's constants rest on (the state-feedback header's formulas).
  const double k1 = j["k"][0], k2 = j["k"][1];
  EXPECT_NEAR(j["kr"].get<double>(),
              j["nu"].get<double>() + k1 * j["nx"][0].get<double>() + k2 * j["nx"][1].get<double>(),
              1e-9);
  EXPECT_NEAR(j["gy"].get<double>(),
              k1 * j["m"][0].get<double>() + k2 * j["m"][1].get<double>() + j["m"][2].get<double>(),
              1e-9);
  // Targets of the square wave (the firmware's tests will assert them): <= 2.95 / 3.75 s.
  const auto& p = j["predictions"]["noise_free"];
  EXPECT_LE(p["steady_high"]["settling_s"].get<double>(), 2.95);
  EXPECT_LE(p["steady_low"]["settling_s"].get<double>(), 3.75);
  EXPECT_LT(p["max_overshoot_percent"].get<double>(), 1.0);
  // Explicit weights are taken as given.
  const auto w = lazoJson("design --controller state-feedback --q1 1 --q2 100 --r 2 --wd 1e-4");
  EXPECT_EQ(w["weights"]["q"][1].get<double>(), 100);
  EXPECT_EQ(w["weights"]["r"].get<double>(), 2);
  EXPECT_NE(w["k"][1].get<double>(), k2);
}

TEST(ControlCommand, StateFeedbackTextCornersAndPlot) {
  const std::string dir = std::string(::testing::TempDir()) + "lazo_sf_plots";
  std::remove((dir + "/state_feedback_square_wave.png").c_str());
  ASSERT_EQ(std::system(("mkdir -p '" + dir + "'").c_str()), 0);
  const Result r =
      runLazo("design --controller state-feedback --tolerance 20 --plots '" + dir + "'", false);
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* s : {"K = [", "M = [", "Kr = ", "gy = ", "x the limit", "#15 R1+R2+C1+C2+",
                        "Ranges seen by the law"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  }
  std::ifstream png(dir + "/state_feedback_square_wave.png", std::ios::binary);
  char sig[4] = {};
  png.read(sig, 4);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
}

TEST(ControlCommand, BadInput) {
  expectLazoFailure("design --controller lqg", "--controller: lqg not in {pi,state-feedback}");
  expectLazoFailure("design --controller state-feedback --gain 2",
                    "--gain applies to --controller pi");
  expectLazoFailure("design --controller state-feedback --robust --q1 3",
                    "--robust chooses the weights");
  expectLazoFailure("design --controller state-feedback --num 1 --den 1,1", "RC ladder");
  expectLazoFailure("design --controller state-feedback --r 0", "--r: '0' is outside 1e-12..1e+12");
  expectLazoFailure("model --time-optimal --edge 2", "--edge must be FROM:TO");
  expectLazoFailure("model --time-optimal --edge 1:0", "non-zero");
  expectLazoFailure("model --edge 1:2", "--edge needs --time-optimal");
}

}  // namespace
