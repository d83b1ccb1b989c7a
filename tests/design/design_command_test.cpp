// `lazo model` and `lazo design` as a user runs them: the seed's numbers in the JSON output, and
// bad input giving one clear line and a non-zero exit.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/lazo_command.hpp"

namespace {

using Result = lazo::test::CommandResult;
using lazo::test::expectLazoFailure;
using lazo::test::lazoJson;
using lazo::test::runLazo;

bool isPng(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f.good() && std::string(sig + 1, 3) == "PNG";
}

TEST(DesignModelCommand, HelpAndSeedPlant) {
  const Result help = runLazo("model --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--r1"), std::string::npos);
  // reference-numbers.md (checked): 0.87886 s^2 + 2.81817 s + 1, poles -0.40633 and -2.80031,
  // damping 1.5031 (seed: 0.8789, 2.8162, -0.4067, -2.7975, 1.5020).
  const auto j = lazoJson("model");
  EXPECT_NEAR(j["plant"]["tf"]["den"][0].get<double>(), 0.87886, 5e-6);
  EXPECT_NEAR(j["plant"]["tf"]["den"][1].get<double>(), 2.81817, 5e-6);
  EXPECT_NEAR(j["poles"][0]["re"].get<double>(), -0.40633, 5e-6);
  EXPECT_NEAR(j["poles"][1]["re"].get<double>(), -2.80031, 5e-6);
  EXPECT_NEAR(j["second_order"]["damping_ratio"].get<double>(), 1.5031, 5e-5);
  EXPECT_NEAR(j["dc_gain"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["seed"]["damping_ratio"].get<double>(), 1.5020);
  // Any TF: 24 / (s^3 + 6 s^2 + 11 s + 6) has DC gain 4 and poles -1, -2, -3.
  const auto t = lazoJson("model --num 24 --den 1,6,11,6");
  EXPECT_NEAR(t["dc_gain"].get<double>(), 4.0, 1e-12);
  EXPECT_NEAR(t["poles"][0]["re"].get<double>(), -1, 1e-9);
}

TEST(DesignModelCommand, AnUnstablePlantsStepHasNoSettling) {
  // 1 / (s - 1): the step response is e^t - 1 (closed form), 22025.47 at the 10-s window's end;
  // it once printed a settling time and 100 % overshoot.
  const auto j = lazoJson("model --num 1 --den 1,-1");
  EXPECT_FALSE(j["stable"].get<bool>());
  EXPECT_TRUE(j["open_loop_step"]["diverges"].get<bool>());
  EXPECT_NEAR(j["open_loop_step"]["value_at_end"].get<double>(), std::exp(10.0) - 1, 1e-3 * 22025);
  EXPECT_FALSE(j["open_loop_step"].contains("final_value_band"));
  const Result text = runLazo("model --num 1 --den 1,-1");
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("grows without bound"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("2 % settling"), std::string::npos) << text.out;
}

TEST(DesignModelCommand, BadInput) {
  expectLazoFailure("model --num 1,0,0 --den 1,1", "improper");
  expectLazoFailure("model --num 1 --den 0,1,1", "leading coefficient is zero");
  expectLazoFailure("model --r1 -5", "--r1: '-5' is outside 1..1e+08 Ohm");
  expectLazoFailure("model --c2 0", "--c2: '0' is outside 1e-12..10 F");
  expectLazoFailure("model --num 1", "both --num and --den");
  expectLazoFailure("model --ts 0", "--ts: '0' is outside 0.0001..10 s");
  expectLazoFailure("model --ts -0.1", "--ts: '-0.1' is outside");
}

TEST(DesignCommand, SeedNumbersSideBySide) {
  const Result help = runLazo("design --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--emit-header"), std::string::npos);
  const auto j = lazoJson("design");
  // reference-numbers.md: K about 1.6, zero 0.406, C(z) zero 0.9594, PM 77.2 deg,
  // continuous settling 4.64 s, peak control 1.69 V.
  EXPECT_NEAR(j["controller"]["gain"].get<double>(), 1.6, 0.03);
  EXPECT_NEAR(j["controller"]["zero"].get<double>(), 0.406, 5e-4);
  EXPECT_NEAR(j["controller"]["difference_equation"]["z0"].get<double>(), 0.9594, 5e-5);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_TRUE(j["continuous"]["margins"]["gain_margin_infinite"].get<bool>());
  EXPECT_TRUE(j["continuous"]["margins"]["gain_margin_db"].is_null());
  const auto& seedGain = j["seed"]["lazo_with_seed_gain"]["continuous"];
  EXPECT_NEAR(seedGain["settling_time_final_value_band"].get<double>(), 4.64, 0.005);
  EXPECT_NEAR(seedGain["peak_control"].get<double>(), 1.69, 0.005);
  EXPECT_NEAR(seedGain["margins"]["phase_margin_deg"].get<double>(), 77.2, 0.1);
  const auto& seedC = j["seed"]["lazo_with_seed_controller"];
  EXPECT_NEAR(seedC["continuous"]["margins"]["phase_margin_deg"].get<double>(), 77.27, 0.005);
  EXPECT_NEAR(seedC["discrete"]["settling_time_final_value_band"].get<double>(), 4.28, 0.005);
  EXPECT_NEAR(seedC["discrete"]["peak_control"].get<double>(), 1.6935, 1e-4);
  EXPECT_EQ(j["seed"]["published"]["settling_time_continuous"].get<double>(), 4.64);
  // The text report shows the columns.
  const Result text = runLazo("design");
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("Seed 001 side by side"), std::string::npos);
}

TEST(DesignCommand, ThePredictionTakesDisturbancesAndNamesThem) {
  // A 47 kOhm load from 20 s on the predicted square wave: named in the JSON and the text; the
  // edges before it as without it, the one it falls in (18..24 s, at 1 V) moved.
  const auto plain = lazoJson("design");
  const auto j = lazoJson("design --load 47k@20");
  const auto& d = j["experiment"]["disturbances"];
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0]["kind"], "load");
  EXPECT_EQ(d[0]["t"].get<double>(), 20.0);
  EXPECT_EQ(d[0]["value"].get<double>(), 47e3);
  const auto& a = plain["experiment"]["edges"];
  const auto& b = j["experiment"]["edges"];
  ASSERT_EQ(a.size(), b.size());
  int disturbedEdges = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    const double t = a[k]["t"].get<double>();
    const double moved =
        std::fabs(a[k]["final_value"].get<double>() - b[k]["final_value"].get<double>());
    if (t < 17.95) {
      EXPECT_EQ(moved, 0.0) << t;
    }
    if (std::fabs(t - 18) < 0.05) {
      EXPECT_GT(moved, 1e-3) << t;
      ++disturbedEdges;
    }
  }
  EXPECT_EQ(disturbedEdges, 1);
  const Result text = runLazo("design --load 47k@20");
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("disturbances: 47 kOhm load across C2 at 20 s"), std::string::npos);
}

TEST(DesignCommand, UnmeetableAndBadInput) {
  expectLazoFailure("design --settling 1", "cannot all be met");
  expectLazoFailure("design --peak-control 1.2", "peak control");
  expectLazoFailure("design --ts 0", "--ts: '0' is outside 0.0001..10 s");
  expectLazoFailure("design --ts -0.1", "--ts: '-0.1' is outside");
  expectLazoFailure("design --num 1 --den 1,0.2,1", "complex");
  expectLazoFailure("design --overshoot 120", "--overshoot: '120' is outside 0..99.9 %");
  expectLazoFailure("design --tolerance 0", "tolerance");
  expectLazoFailure("design --method euler", "--method: euler not in {zoh,tustin,matched}");
  // A slow pole faster than the sample period: the ZOH zero 1 - a Ts cancels nothing (a Ts =
  // 4.06 at Ts = 10 s; 3.8e10 for 1 Ohm and 1 pF, which printed C(z) = 0 (z - 0)/(z - 1)).
  expectLazoFailure("design --ts 10", "1 - a Ts = -3.063 no longer cancels the sampled pole");
  expectLazoFailure("design --r1 1 --r2 1 --c1 1p --c2 1p", "no longer cancels the sampled pole");
}

// A design the firmware cannot run has no record and says why; the readers of settings files
// repeat it. One that misses its specs keeps its record (a student may try it on the bench), and
// `lazo tune` says so before it sends it.
TEST(DesignCommand, ADesignWithoutARecordSaysWhy) {
  const std::string path = testing::TempDir() + "lazo_design_k5.json";
  const Result k5 = runLazo("design --gain 5 --json", false);
  ASSERT_EQ(k5.status, 0);
  const auto j = nlohmann::json::parse(k5.out);
  EXPECT_FALSE(j.contains("record"));
  const std::string problem = j["record_problem"];
  EXPECT_NE(problem.find("K = 5 does not fit"), std::string::npos) << problem;
  std::ofstream(path) << k5.out;
  expectLazoFailure("hil --settings " + path, "the design holds no controller record: K = 5");
  EXPECT_NE(lazoJson("design --ts 0.2")["record_problem"].get<std::string>().find(
                "Ts = 0.2 s is not the firmware's 0.1 s"),
            std::string::npos);

  const Result missed = runLazo("design --settling 0.5 --json", false);
  EXPECT_EQ(missed.status, 1);
  EXPECT_TRUE(nlohmann::json::parse(missed.out).contains("record"));
  std::ofstream(path) << missed.out;
  const Result tune = runLazo("tune --port /nonexistent/tty --settings " + path);
  EXPECT_NE(tune.status, 0);
  EXPECT_NE(tune.out.find("its design does not meet its specs (2 % settling <= 0.5 s"),
            std::string::npos)
      << tune.out;
  EXPECT_NE(tune.out.find("no port /nonexistent/tty"), std::string::npos) << tune.out;
}

// `lazo step-test`'s model JSON as the plant of the state feedback: designed on the ladder with
// the model's poles. Reference: the design on the seed's components, whose TF the model is
// (0.87886 s^2 + 2.81817 s + 1): each predicted edge within 0.1 s of it.
TEST(DesignCommand, StateFeedbackOnAStepTestsModel) {
  const std::string path = testing::TempDir() + "lazo_step_test_plant.json";
  std::ofstream(path) << R"({"format": "lazo-plant", "model": {"num": [0.99],
                             "den": [0.8788554, 2.8181723, 1]}})";
  const auto model = lazoJson("design --controller state-feedback --plant " + path);
  const auto seed = lazoJson("design --controller state-feedback");
  const std::string description = model["plant"]["description"];
  EXPECT_NE(description.find("left out the model's gain 0.99"), std::string::npos) << description;
  EXPECT_EQ(model["plant"]["rc_ladder"]["r1"], 10e3);
  const auto& m = model["predictions"]["noise_free"]["edges"];
  const auto& s = seed["predictions"]["noise_free"]["edges"];
  ASSERT_EQ(m.size(), s.size());
  for (size_t i = 0; i < m.size(); ++i) {
    EXPECT_NEAR(m[i]["settling_s"].get<double>(), s[i]["settling_s"].get<double>(), 0.1 + 1e-9)
        << i;
  }
  EXPECT_FALSE(model["record"].is_null());
  // A model no ladder has: refused, saying why.
  std::ofstream(path) << R"({"model": {"num": [1], "den": [1, 0.2, 1]}})";
  expectLazoFailure("design --controller state-feedback --plant " + path,
                    "the state feedback (x = [v1, v2]) works on an RC ladder: no RC ladder has");
  std::remove(path.c_str());
}

TEST(DesignCommand, EmitHeader) {
  const std::string dir = testing::TempDir();
  const std::string path = dir + "lazo_cmd_header.hpp";
  std::remove(path.c_str());
  expectLazoFailure("design --ts 0.2 --emit-header " + path, "100 ms");
  EXPECT_FALSE(std::ifstream(path).good());
  expectLazoFailure("design --gain 4.5 --emit-header " + path, "Q15");
  EXPECT_FALSE(std::ifstream(path).good());
  const Result ok = runLazo("design --emit-header " + path);
  ASSERT_EQ(ok.status, 0) << ok.out;
  std::ifstream f(path);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("constexpr double kGain = "), std::string::npos);
  // The design's record, the PI searched on the square wave (K 3.366, z0 0.921, clamp-state).
  EXPECT_NE(text.find("constexpr AntiWindup kAntiWindup = AntiWindup::kClampState;"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("constexpr double kZero = 0.92"), std::string::npos) << text;
  std::remove(path.c_str());
}

TEST(DesignCommand, MonteCarloReportsShares) {
  const Result r = runLazo("design --tolerance 5 --samples 40 --json", true);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("monte carlo: 40/40"), std::string::npos);  // progress on stderr
  const auto j = lazoJson("design --tolerance 5 --samples 40");
  const double all = j["monte_carlo"]["share_meeting_all_both"].get<double>();
  EXPECT_GE(all, 0.0);
  EXPECT_LE(all, 1.0);
  EXPECT_EQ(j["monte_carlo"]["samples"].get<int>(), 40);
}

TEST(DesignPlots, ModelAndDesignWritePngs) {
  const std::string dir = testing::TempDir();
  ASSERT_EQ(runLazo("model --plots " + dir).status, 0);
  EXPECT_TRUE(isPng(dir + "/open_loop_step.png"));
  EXPECT_TRUE(isPng(dir + "/open_loop_bode.png"));
  const Result d = runLazo("design --plots " + dir);
  ASSERT_EQ(d.status, 0) << d.out;
  for (const char* name :
       {"loop_bode", "root_locus", "closed_loop_continuous", "closed_loop_discrete"}) {
    EXPECT_TRUE(isPng(dir + "/" + name + ".png")) << name;
  }
}

// The PI searched on the lab's experiment, then run on the real .hex in simavr with the K, z0
// and anti-windup found: every edge after the start within the specs (2 % settling <= 5 s,
// overshoot < 5 %), as predicted; and on a ladder whose falling edge's bound (5.17 s) exceeds
// the settling spec, the reason.
TEST(DesignCommand, SearchesThePiOnTheExperimentTheFirmwareAgrees) {
  const auto j = lazoJson("design");
  const auto& best = j["experiment_search"]["best"];
  ASSERT_TRUE(best["meets_specs"].get<bool>()) << best.dump();
  // The searched PI is the design's record (what --settings files and `lazo tune` carry): its
  // K and z0 within the Q15 rounding (half a step, 1023 / (255 x 32768) / 2 V/V).
  EXPECT_EQ(j["record_source"], "experiment_search");
  EXPECT_NEAR(j["record"]["pi"]["gain"].get<double>(), best["gain"].get<double>(), 6.2e-5);
  EXPECT_NEAR(j["record"]["pi"]["zero"].get<double>(), best["zero"].get<double>(), 1e-4);
  EXPECT_EQ(j["record"]["anti_windup"], best["anti_windup"]);
  EXPECT_EQ(j["record"]["square_half_period"], 6.0);
  EXPECT_EQ(j["experiment_record"]["meets_specs"], true);
  char args[160];
  std::snprintf(args, sizeof args,
                "hil --no-plot --no-compare --gain %.6f --zero %.6f --anti-windup %s",
                best["gain"].get<double>(), best["zero"].get<double>(),
                best["anti_windup"].get<std::string>().c_str());
  const auto run = lazoJson(args);
  int graded = 0;
  for (const auto& e : run["edges"]) {
    if (e["start"].get<bool>()) continue;
    ASSERT_FALSE(e["settling_time"].is_null()) << e.dump();
    EXPECT_LE(e["settling_time"].get<double>(), 5.0 + 0.1) << e.dump();  // one sample
    EXPECT_LT(e["overshoot_percent"].get<double>(), 5.0) << e.dump();
    ++graded;
  }
  EXPECT_EQ(graded, 7);
  const auto slow = lazoJson("design --r1 22e3 --c1 47e-6 --r2 10e3 --c2 100e-6");
  EXPECT_FALSE(slow["experiment_search"]["best"]["meets_specs"].get<bool>());
  ASSERT_EQ(slow["experiment_search"]["limits"].size(), 1u);
  EXPECT_EQ(slow["experiment_search"]["limits"][0],
            "no controller settles the falling edge within 5 s: its time-optimal bound under "
            "0..5 V is 5.17 s");
}

}  // namespace
